#include "eval/html_report.h"

#include <sys/utsname.h>
#include <unistd.h>

#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <spdlog/fmt/fmt.h>
#include <yaml-cpp/yaml.h>

#include "core/version.h"
#include "eval/process.h"
#include "io/atomic_file.h"

namespace hvio::eval {
namespace fs = std::filesystem;
namespace {

std::string base64(const std::string& bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const size_t n = std::min<size_t>(3, bytes.size() - i);
    uint32_t v = 0;
    for (size_t k = 0; k < 3; ++k) {
      v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    }
    for (size_t k = 0; k < 4; ++k) {
      out += k <= n ? kDigits[(v >> (18 - 6 * k)) & 0x3f] : '=';
    }
  }
  return out;
}

// SVG text as the body of a data URI in a double-quoted attribute, a quarter smaller than base64:
// percent-encoded only what a URL would read otherwise (% and #, escape and fragment), line breaks
// and tabs (which a URL parser drops) as spaces, & and " as the attribute needs them.
std::string svgUriText(const std::string& svg) {
  std::string out;
  out.reserve(svg.size() + svg.size() / 16);
  for (const char c : svg) {
    switch (c) {
      case '%':
        out += "%25";
        break;
      case '#':
        out += "%23";
        break;
      case '\n':
      case '\r':
      case '\t':
        out += ' ';  // as SVG reads white space outside xml:space="preserve"; a URL drops these
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

// Escaped text with `code` spans.
std::string inlineHtml(const std::string& text) {
  std::string out;
  bool code = false;
  for (const char c : text) {
    if (c == '`') {
      out += code ? "</code>" : "<code>";
      code = !code;
    } else {
      out += htmlEscape(std::string(1, c));
    }
  }
  if (code) out += "</code>";
  return out;
}

std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string body = trim(line);
  if (!body.empty() && body.front() == '|') body.erase(0, 1);
  if (!body.empty() && body.back() == '|') body.pop_back();
  std::stringstream s(body);
  std::string cell;
  while (std::getline(s, cell, '|')) out.push_back(trim(cell));
  if (!body.empty() && body.back() == '|') out.emplace_back();
  return out;
}

// A number as the table's sorting script reads it (leading sign, digits, point).
bool isNumber(const std::string& cell) {
  char* end = nullptr;
  const std::string t = trim(cell);
  if (t.empty()) return false;
  std::strtod(t.c_str(), &end);
  return end != t.c_str();
}

std::string tableHtml(const std::vector<std::string>& lines) {
  std::string out = "<table class=\"sortable\">\n<thead><tr>";
  for (const std::string& h : cells(lines[0])) out += "<th>" + inlineHtml(h) + "</th>";
  out += "</tr></thead>\n<tbody>\n";
  for (size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].find("---") != std::string::npos &&
        trim(lines[i]).find_first_not_of("|-: ") == std::string::npos) {
      continue;  // the separator line
    }
    out += "<tr>";
    for (const std::string& c : cells(lines[i])) {
      out += (isNumber(c) ? "<td class=\"num\">" : "<td>") + inlineHtml(c) + "</td>";
    }
    out += "</tr>\n";
  }
  return out + "</tbody>\n</table>\n";
}

std::string firstLineWith(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) return trim(line.substr(key.size()));
  }
  return "";
}

std::string machine() {
  std::string host = "unknown host";
  char name[256] = {};
  if (gethostname(name, sizeof(name) - 1) == 0) host = name;
  std::string cpu = firstLineWith("/proc/cpuinfo", "model name");
  if (!cpu.empty() && cpu.front() == ':') cpu = trim(cpu.substr(1));
  const std::string mem = firstLineWith("/proc/meminfo", "MemTotal:");
  const double mem_gib = mem.empty() ? 0.0 : std::strtod(mem.c_str(), nullptr) / (1024.0 * 1024.0);
  std::string os = firstLineWith("/etc/os-release", "PRETTY_NAME=");
  if (os.size() >= 2 && os.front() == '"') os = os.substr(1, os.size() - 2);
  utsname u{};
  const std::string kernel = uname(&u) == 0 ? std::string(u.sysname) + " " + u.release : "";
  return fmt::format("{}: {}, {} cores, {:.1f} GiB; {} ({})", host, cpu.empty() ? "CPU?" : cpu,
                     std::thread::hardware_concurrency(), mem_gib, os.empty() ? "OS?" : os, kernel);
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%d %H:%M:%S UTC", &tm);
  return text;
}

void flatten(const YAML::Node& node, const std::string& prefix,
             std::vector<std::pair<std::string, std::string>>* out) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      flatten(kv.second, prefix.empty() ? key : prefix + "." + key, out);
    }
    return;
  }
  if (node.IsScalar()) {
    out->emplace_back(prefix, node.as<std::string>());
    return;
  }
  YAML::Emitter flow;
  flow << YAML::Flow << node;
  out->emplace_back(prefix, flow.c_str());
}

constexpr const char* kStyle = R"(
body { font: 14px/1.45 system-ui, sans-serif; margin: 2em auto; max-width: 82em; padding: 0 1em;
       color: #222; }
h1 { font-size: 1.6em; } h2 { font-size: 1.3em; margin-top: 1.6em; } h3 { font-size: 1.1em; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.92em; }
th, td { border-bottom: 1px solid #ddd; padding: 0.25em 0.6em; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; }
th { cursor: pointer; background: #f4f4f4; position: sticky; top: 0; }
th[aria-sort=ascending]::after { content: " \25B2"; } th[aria-sort=descending]::after { content: " \25BC"; }
figure { display: inline-block; margin: 0.5em 1em 0.5em 0; vertical-align: top; }
figure img { max-width: 100%; width: 42em; } figcaption { font-size: 0.9em; color: #555; }
.failed { color: #a00; } .note { color: #555; } code, pre { font-size: 0.9em; }
pre { background: #f6f6f6; padding: 0.6em; overflow-x: auto; white-space: pre-wrap; }
)";

// Sorts a table by the clicked header's column, toggling the direction; numbers (a leading
// number, "+12.3 %", "[+1, +2] %" by its first) compare as numbers, empty and "n/a" cells go last.
constexpr const char* kScript = R"(
document.querySelectorAll('table.sortable').forEach(function (table) {
  var heads = table.tHead.rows[0].cells;
  Array.prototype.forEach.call(heads, function (th, col) {
    th.addEventListener('click', function () {
      var asc = th.getAttribute('aria-sort') !== 'ascending';
      Array.prototype.forEach.call(heads, function (h) { h.removeAttribute('aria-sort'); });
      th.setAttribute('aria-sort', asc ? 'ascending' : 'descending');
      var body = table.tBodies[0];
      var rows = Array.prototype.slice.call(body.rows);
      var key = function (row) {
        var t = row.cells[col] ? row.cells[col].textContent.trim() : '';
        var n = parseFloat(t.replace(/^[\[(<]\s*/, ''));
        return {missing: t === '' || t === 'n/a', number: n, text: t};
      };
      rows.sort(function (a, b) {
        var x = key(a), y = key(b);
        if (x.missing !== y.missing) return x.missing ? 1 : -1;
        var c = !isNaN(x.number) && !isNaN(y.number) ? x.number - y.number
                                                     : x.text.localeCompare(y.text);
        return asc ? c : -c;
      });
      rows.forEach(function (r) { body.appendChild(r); });
    });
  });
});
)";

}  // namespace

std::string htmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string markdownToHtml(const std::string& markdown) {
  std::stringstream in(markdown);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::string out;
  for (size_t i = 0; i < lines.size();) {
    const std::string line = trim(lines[i]);
    if (line.empty()) {
      ++i;
    } else if (line[0] == '#') {
      const size_t level = line.find_first_not_of('#');
      const std::string h = "h" + std::to_string(std::min<size_t>(level + 1, 6));
      out += "<" + h + ">" + inlineHtml(trim(line.substr(level))) + "</" + h + ">\n";
      ++i;
    } else if (line[0] == '|') {
      std::vector<std::string> table;
      for (; i < lines.size() && trim(lines[i]).rfind('|', 0) == 0; ++i) table.push_back(lines[i]);
      out += tableHtml(table);
    } else if (line.rfind("- ", 0) == 0) {
      out += "<ul>\n";
      for (; i < lines.size() && trim(lines[i]).rfind("- ", 0) == 0; ++i) {
        out += "<li>" + inlineHtml(trim(lines[i]).substr(2)) + "</li>\n";
      }
      out += "</ul>\n";
    } else {
      std::string paragraph;
      for (; i < lines.size() && !trim(lines[i]).empty() && trim(lines[i])[0] != '#' &&
             trim(lines[i])[0] != '|' && trim(lines[i]).rfind("- ", 0) != 0;
           ++i) {
        paragraph += (paragraph.empty() ? "" : " ") + trim(lines[i]);
      }
      out += "<p>" + inlineHtml(paragraph) + "</p>\n";
    }
  }
  return out;
}

std::string figureHtml(const std::string& path, const std::string& caption) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return "";
  const bool svg = fs::path(path).extension() == ".svg";
  const std::string uri = svg ? "data:image/svg+xml," + svgUriText(readFile(path))
                              : "data:image/png;base64," + base64(readFile(path));
  return "<figure><img alt=\"" + htmlEscape(caption) + "\" src=\"" + uri + "\"><figcaption>" +
         htmlEscape(caption) + "</figcaption></figure>\n";
}

std::string provenanceHtml(const std::vector<std::string>& argv) {
  std::string out = "<h2>How it was made</h2>\n";
  std::error_code ec;
  const std::string cwd = fs::current_path(ec).string();
  if (!argv.empty()) {
    out += "<pre>cd " + htmlEscape(shellQuote(cwd)) + "\n" + htmlEscape(shellCommand(argv)) +
           "</pre>\n";
  }
  out += "<table>\n<tr><td>hvio</td><td>" + htmlEscape(kVersion) + " (git " +
         htmlEscape(gitRevision()) + ")</td></tr>\n<tr><td>machine</td><td>" +
         htmlEscape(machine()) + "</td></tr>\n<tr><td>date</td><td>" + utcNow() +
         "</td></tr>\n</table>\n";
  return out;
}

std::vector<std::pair<std::string, std::string>> runConfig(const std::string& run_json) {
  std::vector<std::pair<std::string, std::string>> out;
  try {
    const YAML::Node root = YAML::LoadFile(run_json);
    if (root.IsMap() && root["config"]) flatten(root["config"], "", &out);
  } catch (const YAML::Exception&) {
    out.clear();  // a missing or damaged run.json: the report goes without its config
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string settingsHtml(const std::vector<std::pair<std::string, std::string>>& settings) {
  std::string out =
      "<table class=\"sortable\">\n<thead><tr><th>key</th><th>value</th></tr></thead>\n<tbody>\n";
  for (const auto& [key, value] : settings) {
    out += "<tr><td><code>" + htmlEscape(key) + "</code></td><td>" + htmlEscape(value) +
           "</td></tr>\n";
  }
  return out + "</tbody>\n</table>\n";
}

void writeHtmlPage(const std::string& path, const std::string& title, const std::string& body) {
  writeFileAtomically(path, [&](std::ostream& out) {
    out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
        << htmlEscape(title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n<body>\n<h1>"
        << htmlEscape(title) << "</h1>\n"
        << body << "<script>" << kScript << "</script>\n</body>\n</html>\n";
  });
}

void writeEvalReport(const std::string& dir, const std::vector<std::string>& command_line,
                     const std::string& run_json) {
  const fs::path out(dir);
  std::string body = markdownToHtml(readFile((out / "table.md").string()));
  std::string figures;
  const std::pair<const char*, const char*> kFigures[] = {
      {"trajectory_top", "trajectory, top view"},
      {"trajectory_side", "trajectory, side views"},
      {"errors_position", "position error over time (paper Fig. 8/10)"},
      {"errors_init_window", "errors in the init window (Fig. 5)"},
      {"homography_indicator", "homography indicator (eq. 21, Fig. 9)"},
      {"pixel_deviation", "the back end's pixel deviations and whitened residuals"}};
  for (const auto& [stem, caption] : kFigures) {
    const std::string svg = (out / (std::string(stem) + ".svg")).string();
    const std::string png = (out / (std::string(stem) + ".png")).string();
    figures += figureHtml(fs::exists(svg) ? svg : png, caption);
  }
  if (!figures.empty()) body += "<h2>Figures</h2>\n" + figures;
  const auto settings = runConfig(run_json);  // empty without run.json
  if (!settings.empty()) {
    body += "<h2>Config</h2>\n<details><summary>every setting of the run (" +
            std::to_string(settings.size()) + ")</summary>\n" + settingsHtml(settings) +
            "</details>\n";
  }
  body += provenanceHtml(command_line);
  writeHtmlPage((out / "report.html").string(), "hvio evaluation", body);
}

}  // namespace hvio::eval
