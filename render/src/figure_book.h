#pragma once
// Internal: what every page of figures keeps while it draws: the figures folder, the files
// written, the page being built (report_html.h), the notes on what was skipped, and one
// off-screen context for all the figures. The study pages and the compare page both use it.

#include <exception>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "report_html.h"
#include "silodem/render/offscreen_context.h"

namespace silodem::render::detail {

class FigureBook {
 public:
  FigureBook(std::filesystem::path figures, std::function<void(const std::string&)> log)
      : figures_(std::move(figures)), log_(std::move(log)) {}

 protected:
  // Draws one figure into figures/<file> and lists it on the page under `section`; a failure
  // is noted and skipped, never fatal for the others.
  template <class Draw>
  void figure(const std::string& file, const std::string& section, const std::string& caption, Draw draw) {
    const std::filesystem::path png = figures_ / file;
    try {
      draw(png);
      written_.push_back(png);
      report_.figures.push_back({"figures/" + file, caption, section});
    } catch (const std::exception& e) {
      note(file + " not drawn: " + e.what());
    }
  }

  // A piece skipped: on the page's notes, and told to the log.
  // The page says it without the machine's paths; the log keeps them.
  void note(const std::string& what) {
    report_.notes.push_back(withoutFolder(what, figures_.parent_path()));
    if (log_) log_(what);
  }

  OffscreenContext& gl() {
    if (!gl_) gl_ = std::make_unique<OffscreenContext>();
    return *gl_;
  }

  std::filesystem::path figures_;
  std::function<void(const std::string&)> log_;
  std::unique_ptr<OffscreenContext> gl_;
  Report report_;
  std::vector<std::filesystem::path> written_;
};

}  // namespace silodem::render::detail
