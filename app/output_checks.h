#pragma once
// Where silodem may write: checked before a run starts, so a refusal leaves nothing behind.
#include <string>

namespace silodem::app {

// ./silodem-out/<name>-<local time>, with -2, -3, ... until it names nothing yet.
std::string freshOutDir(const std::string& name);

// "" when a file can be created (and is removed again) in the folder `dir`, else why not.
// access(W_OK) is not asked: root passes it on /proc, where no file can be made.
std::string probeWritable(const std::string& dir);

// The folder a run writes (`--out`, or the default one) and the packing cache beside it
// (<parent of dir>/packings): throws ConfigError naming --out when either could not be made
// and written, when dir holds a result or an interrupted run, or when another process holds it.
void checkRunOutput(const std::string& dir);

// A file to be written (`field` names the option): its folder must take a new file and the
// path must not be a folder. Throws ConfigError.
void checkOutputFile(const std::string& field, const std::string& path);

}  // namespace silodem::app
