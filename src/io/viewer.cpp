// viewer.html: the template of src/io/viewer/ (embedded at build time by
// cmake/embed_text.cmake) with its CSS, its JavaScript and the frames file (base64) put in.
#include <stdexcept>
#include <string>
#include <string_view>

#include "fragsim/io/viewer.hpp"
#include "io/atomic_file.hpp"
#include "io/markup.hpp"
#include "io/frames.hpp"

#include "viewer_css.inc"
#include "viewer_html.inc"
#include "viewer_js.inc"

namespace fragsim {
namespace {

std::string_view text_of(const char* data, std::size_t size_with_nul) { return {data, size_with_nul - 1}; }

}  // namespace

void write_viewer_html(const std::filesystem::path& path, const std::string& frames_bytes, const std::string& title) {
  const std::string_view tpl = text_of(kViewerHtml, sizeof kViewerHtml);
  const std::string page_title = escape_markup(title.empty() ? std::string("fragsim run") : "fragsim: " + title);
  const std::string_view js = text_of(kViewerJs, sizeof kViewerJs);
  if (js.find("</script") != std::string_view::npos)
    throw std::logic_error("write_viewer_html: viewer.js must not contain </script");
  // Each placeholder in the template stands for its text; the template's own text never
  // holds a '@' otherwise, so one left-to-right pass replaces them all.
  std::string out;
  out.reserve(tpl.size() + js.size() + frames_bytes.size() / 3 * 4 + 4096);
  std::size_t pos = 0;
  while (pos < tpl.size()) {
    const std::size_t at = tpl.find('@', pos);
    if (at == std::string_view::npos) {
      out.append(tpl.substr(pos));
      break;
    }
    out.append(tpl.substr(pos, at - pos));
    const std::size_t end = tpl.find('@', at + 1);
    if (end == std::string_view::npos) throw std::logic_error("write_viewer_html: an unmatched @ in viewer.html");
    const std::string_view key = tpl.substr(at + 1, end - at - 1);
    if (key == "TITLE")
      out += page_title;
    else if (key == "VIEWER_CSS")
      out.append(text_of(kViewerCss, sizeof kViewerCss));
    else if (key == "VIEWER_JS")
      out.append(js);
    else if (key == "FRAMES_BASE64")
      out += base64_encode(frames_bytes);
    else
      throw std::logic_error("write_viewer_html: unknown placeholder @" + std::string(key) + "@ in viewer.html");
    pos = end + 1;
  }
  try {
    write_file_atomically(path, out);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("write_viewer_html: cannot write '" + path.string() + "': " + e.what());
  }
}

}  // namespace fragsim
