// report.html: one self-contained page (figures as data URIs, inline style and script, nothing
// fetched) that holds a comparison or an evaluation with the commands, the hvio revision, the
// machine and the date that made it. These are its parts; compare_report.cpp and evaluate.cpp
// put them together.
#pragma once

#include <string>
#include <vector>

namespace hvio::eval {

// Text with &, <, >, " and ' as HTML entities.
std::string htmlEscape(const std::string& text);

// HTML of the markdown hvio writes (compare.md, table.md): `#` headings (one level down, so that
// the page keeps its own h1), pipe tables as sortable tables, `- ` lists and paragraphs, with
// `backquoted` text as code.
std::string markdownToHtml(const std::string& markdown);

// A <figure> holding the file as a data URI under its caption: an .svg as its text (the few
// characters a URL would misread percent-encoded), a .png in base64; "" when the file does not
// exist.
std::string figureHtml(const std::string& path, const std::string& caption);

// The section that says what made the page: the command (argv, empty: not known) and the folder
// it ran in, the hvio
// version and git revision, the machine (host, CPU, cores, memory, OS) and the date in UTC.
std::string provenanceHtml(const std::vector<std::string>& argv);

// A run.json's "config" (the effective config of the run) as "a.b.c" -> value lines in key
// order, values in YAML flow style; empty if the file is missing or has no config. Never throws:
// a report shows what it can.
std::vector<std::pair<std::string, std::string>> runConfig(const std::string& run_json);

// Settings (runConfig's) as a sortable key / value table.
std::string settingsHtml(const std::vector<std::pair<std::string, std::string>>& settings);

// Writes the page atomically: the title, the style, the body and the script that sorts a table
// by the column whose header is clicked (numbers as numbers, empty and "n/a" cells last).
void writeHtmlPage(const std::string& path, const std::string& title, const std::string& body);

// DIR/report.html of one evaluation in DIR: table.md, the figures (SVG where drawn, else PNG),
// the run's effective config (run_json, may be empty) and how it was made.
void writeEvalReport(const std::string& dir, const std::vector<std::string>& command_line,
                     const std::string& run_json);

}  // namespace hvio::eval
