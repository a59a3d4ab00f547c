#include "text_style.h"

#include <vtkStdString.h>
#include <vtkTextProperty.h>
#include <vtkTextRenderer.h>

#include <algorithm>
#include <filesystem>

#include "silodem/render/render_error.h"

namespace silodem::render::detail {

namespace {

const std::string& fontFile(bool bold) {
  static const std::string regular = [] {
    const char* p = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
    return std::filesystem::exists(p) ? std::string(p) : std::string();
  }();
  static const std::string boldFace = [] {
    const char* p = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";
    return std::filesystem::exists(p) ? std::string(p) : regular;
  }();
  return bold ? boldFace : regular;
}

}  // namespace

FontSizes fontSizesFor(int width, int height) {
  const double s = std::clamp(std::min(width / 1200.0, height / 900.0), 0.55, 5.0);
  auto px = [s](double base) { return std::max(9, static_cast<int>(base * s + 0.5)); };
  return {px(30), px(24), px(20), px(20)};
}

void setFont(vtkTextProperty* text, int size, bool bold) {
  if (!text) return;
  const std::string& file = fontFile(bold);
  if (!file.empty()) {
    text->SetFontFamily(VTK_FONT_FILE);
    text->SetFontFile(file.c_str());
    text->SetBold(false);  // the file is the bold face already
  } else {
    text->SetFontFamilyToArial();
    text->SetBold(bold);
  }
  text->SetFontSize(size);
  text->SetItalic(false);
  text->SetShadow(false);
  text->SetColor(0.1, 0.1, 0.1);
}

std::array<int, 4> textBox(vtkTextProperty* text, const std::string& s) {
  std::array<int, 4> box{0, 0, 0, 0};
  if (!text || s.empty()) return box;
  // vtkTextActor renders at its window's DPI, which nothing here changes from VTK's 72.
  constexpr int kWindowDpi = 72;
  vtkTextRenderer* renderer = vtkTextRenderer::GetInstance();
  if (!renderer || !renderer->GetBoundingBox(text, vtkStdString(s), box.data(), kWindowDpi))
    throw RenderError("cannot measure the text '" + s + "': no FreeType text renderer");
  return box;
}

std::string sym(const std::string& unicode, const std::string& ascii) {
  return fontFile(false).empty() ? ascii : unicode;
}

}  // namespace silodem::render::detail
