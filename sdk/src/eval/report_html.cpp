// index.html of an evaluation: one self-contained page (inline CSS, images as data:
// URIs, no script from anywhere else), readable offline.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "mcdt/version.hpp"
#include "report_sections.hpp"
#include "svg_util.hpp"

namespace fs = std::filesystem;

namespace mcdt::eval::report {

namespace {

using svg::escape;

constexpr int kFramesPerRobot = 3;  // annotated frames shown per robot and run

std::string base64(const std::string& in) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((in.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const unsigned n = (unsigned char)in[i] << 16 | (i + 1 < in.size() ? (unsigned char)in[i + 1] << 8 : 0) |
                       (i + 2 < in.size() ? (unsigned char)in[i + 2] : 0);
    out += k[(n >> 18) & 63];
    out += k[(n >> 12) & 63];
    out += i + 1 < in.size() ? k[(n >> 6) & 63] : '=';
    out += i + 2 < in.size() ? k[n & 63] : '=';
  }
  return out;
}

std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

/// <img> with the file inline; an <img> without source (and its alt text) when missing,
/// so a browser check sees the broken image.
std::string image(const fs::path& file, const std::string& alt) {
  const std::string bytes = read_file(file);
  const std::string mime = file.extension() == ".png" ? "image/png" : "image/svg+xml";
  if (bytes.empty()) return "<img alt=\"missing: " + escape(alt) + "\">";
  return "<img alt=\"" + escape(alt) + "\" src=\"data:" + mime + ";base64," + base64(bytes) + "\">";
}

std::string html_table(const Table& t) {
  std::string h = "<div class=\"scroll\"><table><thead><tr>";
  for (const auto& c : t.header) h += "<th>" + escape(c) + "</th>";
  h += "</tr></thead><tbody>";
  for (const auto& row : t.rows) {
    h += "<tr>";
    for (const auto& c : row) h += "<td>" + escape(c) + "</td>";
    h += "</tr>";
  }
  return h + "</tbody></table></div>\n";
}

/// The commit of the checkout holding the evaluation file ("+ local changes" when dirty).
std::string git_commit(const std::string& file) {
  const std::string dir = fs::path(file).parent_path().string();
  auto run = [](const std::string& cmd) {
    std::string out;
    std::unique_ptr<FILE, int (*)(FILE*)> p(popen(cmd.c_str(), "r"), pclose);
    if (!p) return out;
    std::array<char, 256> buf{};
    while (fgets(buf.data(), buf.size(), p.get())) out += buf.data();
    while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
    return out;
  };
  const std::string q = "'" + dir + "'";
  const std::string head = run("git -C " + q + " rev-parse HEAD 2>/dev/null");
  if (head.empty()) return "unknown (not in a git checkout)";
  const bool dirty = !run("git -C " + q + " status --porcelain --untracked-files=no 2>/dev/null").empty();
  return head + (dirty ? " + local changes" : "");
}

/// A path relative to the working directory when it lies below it (the report then
/// reads the same on every checkout), else as given.
std::string shown_path(const std::string& path) {
  std::error_code ec;
  const fs::path rel = fs::relative(path, fs::current_path(ec), ec);
  if (ec || rel.empty() || *rel.begin() == "..") return path;
  return rel.string();
}

std::string configuration(const EvaluationSpec& eval) {
  std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
  Table files{{"scenario", "fleet file", "reference"}, {}};
  for (const auto& s : eval.scenarios)
    files.rows.push_back({s.name, shown_path(s.fleet),
                          s.reference == Reference::kSquare ? "square, side " + fixed(s.square_side, 2) + " m"
                                                            : "mean point"});
  Table sets{{"dataset", "overlay", "evaluated robots", "flight"}, {}};
  for (const auto& d : eval.datasets) {
    std::string robots;
    for (const auto& r : d.evaluate) robots += (robots.empty() ? "" : ", ") + r;
    sets.rows.push_back({d.name, d.overlay.empty() ? "-" : shown_path(d.overlay), robots,
                         d.replay_online_flight ? "replays the online flight" : "flies its controllers"});
  }
  std::string h = "<h2 id=\"configuration\">Configuration</h2>\n<ul>";
  h += "<li>evaluation file: <code>" + escape(shown_path(eval.file)) + "</code></li>";
  h += "<li>seeds: " + std::to_string(eval.seeds) + " from " + std::to_string(eval.first_seed) + "; " +
       fixed(eval.duration_s, 1) + " s simulated per run</li>";
  h += "<li>MCDT SDK " + std::string(kSdkVersionString) + " (plugin ABI " + std::to_string(kPluginAbiVersion) +
       ")</li>";
  h += "<li>git commit: <code>" + escape(git_commit(eval.file)) + "</code></li>";
  h += "<li>written " + std::string(when) + "</li></ul>\n";
  return h + html_table(files) + html_table(sets);
}

/// A few annotated frames of a run, if a video_writer node wrote PNGs for it.
std::string frames(const fs::path& out, const RunOutcome& r) {
  const fs::path dir = out / frames_folder(r.scenario, r.dataset, r.seed);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return {};
  std::string h;
  std::vector<fs::path> robots;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.is_directory()) robots.push_back(e.path());
  std::sort(robots.begin(), robots.end());
  for (const auto& robot : robots) {
    std::vector<fs::path> pngs;
    for (const auto& e : fs::directory_iterator(robot, ec))
      if (e.path().extension() == ".png") pngs.push_back(e.path());
    std::sort(pngs.begin(), pngs.end());
    const std::size_t n = std::min<std::size_t>(kFramesPerRobot, pngs.size());
    for (std::size_t k = 0; k < n; ++k) {  // evenly over the run, the last one included
      const fs::path& f = pngs[n == 1 ? 0 : k * (pngs.size() - 1) / (n - 1)];
      h += "<figure>" + image(f, robot.filename().string() + " " + f.filename().string()) + "<figcaption>" +
           escape(robot.filename().string() + ", " + f.filename().string()) + "</figcaption></figure>";
    }
  }
  return h.empty() ? h : "<div class=\"frames\">" + h + "</div>\n";
}

std::string drill_down(const EvaluationSpec& eval, const std::vector<RunOutcome>& runs, const fs::path& out,
                       const std::string& scenario) {
  std::string h = "<h3>Per seed</h3>\n";
  for (int s = 0; s < eval.seeds; ++s) {
    const std::uint64_t seed = eval.first_seed + std::uint64_t(s);
    std::string body;
    bool separation = false;
    for (const auto& r : runs) {
      if (r.scenario != scenario || r.seed != seed) continue;
      if (!separation && fs::exists(out / separation_file(r))) {
        body += image(out / separation_file(r), "angular separation, seed " + std::to_string(seed));
        separation = true;
      }
      body += "<h4>" + escape(r.dataset) + "</h4>\n" + html_table(run_table(r));
      if (fs::exists(out / map_file(r))) body += image(out / map_file(r), "map, " + r.dataset);
      body += frames(out, r);
    }
    h += "<details><summary>seed " + std::to_string(seed) + "</summary>\n" + body + "</details>\n";
  }
  return h;
}

// Counts the images that loaded once the page has, for a reader (a banner when one did
// not) and for the browser test (body's data-images-loaded). Inline: nothing is fetched.
constexpr const char* kImageCheck = R"(<script>
window.addEventListener('load', function () {
  var imgs = document.images, ok = 0;
  for (var i = 0; i < imgs.length; ++i) if (imgs[i].complete && imgs[i].naturalWidth > 0) ++ok;
  document.body.setAttribute('data-images-loaded', ok + '/' + imgs.length);
  if (ok < imgs.length) document.getElementById('broken').textContent = (imgs.length - ok) + ' image(s) failed to load';
});
</script>
)";

constexpr const char* kStyle = R"(<style>
body{font-family:sans-serif;max-width:1400px;margin:1em auto;padding:0 1em;color:#222}
table{border-collapse:collapse;margin:.5em 0 1em;font-size:13px}
th,td{border:1px solid #bbb;padding:3px 6px;text-align:right;white-space:nowrap}th{background:#eee}
.scroll{overflow-x:auto}
td:first-child,th:first-child{text-align:left}img{max-width:100%;display:block;margin:.5em 0}
details{margin:.3em 0;padding:.2em .5em;border:1px solid #ddd}summary{cursor:pointer;font-weight:bold}
.frames{display:flex;flex-wrap:wrap;gap:8px}.frames figure{margin:0;max-width:32%}
figcaption{font-size:12px;color:#555}#broken{color:#b00;font-weight:bold}
</style>
)";

}  // namespace

std::string frames_folder(const std::string& scenario, const std::string& dataset, std::uint64_t seed) {
  return "frames/" + slug(scenario) + "_" + slug(dataset) + "_seed" + std::to_string(seed);
}

Status write_html(const EvaluationSpec& eval, const std::vector<RunOutcome>& runs,
                  const std::vector<ScenarioSection>& sections, const std::string& out_dir) {
  const fs::path out(out_dir);
  std::string h = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>MCDT results: " +
                  escape(eval.name) + "</title>\n" + kStyle + "</head>\n<body>\n<h1>Results: " + escape(eval.name) +
                  "</h1>\n<p id=\"broken\"></p>\n<p>" + escape(summary_text(eval, runs.size())) +
                  " <a href=\"#configuration\">Configuration</a> · <code>results.md</code> · "
                  "<code>results.csv</code></p>\n";
  for (const auto& s : sections) {
    h += "<h2>" + escape(s.name) + " (" + escape(s.reference) + ")</h2>\n" + html_table(s.table);
    for (const auto& f : s.failures) h += "<p class=\"failure\">" + escape(f) + "</p>\n";
    h += image(out / s.plot_file, s.error.title) + image(out / s.plot_truth_file, s.error_truth.title);
    h += drill_down(eval, runs, out, s.name);
  }
  h += configuration(eval) + kImageCheck + "</body></html>\n";
  std::ofstream f(out / "index.html");
  f << h;
  if (!f) return Unavailable("cannot write " + (out / "index.html").string());
  return OkStatus();
}

}  // namespace mcdt::eval::report
