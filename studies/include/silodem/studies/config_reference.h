#pragma once
// The table of config fields (config_fields.h) as text for people: the Markdown reference
// committed as docs/config.md, and one resolved config annotated field by field. Both are
// generated, so neither can drift from what the reader and the range checks do.
#include <string>

#include "silodem/studies/study_config.h"

namespace silodem::studies {

// docs/config.md: every field by section, with its type, unit, range, the studies that read
// it, its help and the rules checked against other fields. `silodem config-reference` prints
// it; tests/test_config.cpp checks that the committed file is this text.
std::string configReferenceMarkdown();

// One line per field of the study's JSON: "packing.n = 3000  mobile grains poured", with the
// unit, and a note where the study does not read the field or replaces it by one of its own.
// `silodem show STUDY --fields` prints it.
std::string annotatedConfig(const StudyConfig& config);

}  // namespace silodem::studies
