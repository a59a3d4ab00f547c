#pragma once
// Render VTK scenes into PNG files, checked and written atomically.

#include <filesystem>
#include <vector>

class vtkRenderer;
class vtkContextView;

namespace silodem::render {

class OffscreenContext;

// Renders `layers` (renderers with their own viewports, drawn in order into one window of
// width x height pixels) and writes a PNG to `png`: first to a temporary file beside it, then
// renamed, so a reader never sees half a file. Before writing, the pixels are checked: a
// uniform (e.g. all black) or empty image throws RenderError and leaves no file.
// `context` may be null: a fresh one is made for this call (slower: shaders compile again).
// The renderers are removed from the window afterwards; the caller keeps ownership.
// `supersample` > 1 renders at that many times the size and averages down to width x height
// (smooth lines without multisampling); the scene must then be laid out for the larger size.
void renderToPng(const std::vector<vtkRenderer*>& layers, int width, int height,
                 const std::filesystem::path& png, OffscreenContext* context = nullptr,
                 int supersample = 1);

inline void renderToPng(vtkRenderer* renderer, int width, int height,
                        const std::filesystem::path& png, OffscreenContext* context = nullptr,
                        int supersample = 1) {
  renderToPng(std::vector<vtkRenderer*>{renderer}, width, height, png, context, supersample);
}

// A vtkContextView (charts) drawn the same way: its renderer is lent to the off-screen window
// for the duration of the call, then handed back to the view.
void renderToPng(vtkContextView* view, int width, int height, const std::filesystem::path& png,
                 OffscreenContext* context = nullptr);

}  // namespace silodem::render
