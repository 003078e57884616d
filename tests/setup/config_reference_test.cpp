// The configuration reference in docs/daemon.md against the config readers themselves: every key
// the readers accept has a row, every row is a key they accept, and a default written as one
// `value` is the value the reader keeps when the key is left out.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include "setup/daemon_config.hpp"
#include "setup/simulation_config.hpp"
#include "support/temp_dir.hpp"

namespace myofem::io {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = MYOFEM_SOURCE_DIR;
const fs::path kReference = kSource / "docs" / "daemon.md";

// Relative tolerance of a documented numeric default against the reader's (the docs round to
// the digits the code writes, e.g. 1e-4).
constexpr double kDefaultRelativeTolerance = 1e-9;

// One folder per test: ctest runs the tests of this file side by side, and a probe one test
// wrote while another read it made that one fail (seen on a full run, -j2).
fs::path probe_dir() {
  const fs::path d =
      test::test_temp_dir("myofem_config_reference");  // one per test: ctest runs them side by side
  return d;
}

std::string write(const std::string& name, const std::string& text) {
  const fs::path p = probe_dir() / name;
  std::ofstream(p) << text;
  return p.string();
}

// The reference's name of a key path: list items, regions and attachments by a generic name
// ("muscles[0].mvc" -> "muscles[].mvc", "materials.belly.density" ->
// "materials.<region>.density"). (No <regex>: GCC 12 warns inside it at -O2 with sanitizers.)
std::string reference_name(const std::string& path) {
  for (const char* list : {"muscles[", "limbs["}) {
    const std::string prefix = list;
    if (path.rfind(prefix, 0) == 0) return prefix + "]" + path.substr(path.find(']') + 1);
  }
  for (const auto& [section, generic_name] :
       {std::pair{"materials.", "<region>"}, std::pair{"attachments.", "<name>"}}) {
    const std::string prefix = section;
    if (path.rfind(prefix, 0) != 0) continue;
    const size_t name_end = path.find('.', prefix.size());
    return prefix + generic_name + (name_end == std::string::npos ? "" : path.substr(name_end));
  }
  return path;
}

std::string trimmed(const std::string& s) {
  const size_t begin = s.find_first_not_of(' ');
  return begin == std::string::npos ? "" : s.substr(begin, s.find_last_not_of(' ') - begin + 1);
}

void merge(const KeyLog& log, std::map<std::string, KeyLog::Key>* into) {
  for (const auto& [path, key] : log.keys) {
    KeyLog::Key& k = (*into)[reference_name(path)];
    if (k.type.empty()) k.type = key.type;
    if (key.defaulted && !k.defaulted) k = key;
  }
}

// Every key the readers accept, over configs that reach every section: one leaving every key
// out (the defaults), and one naming each kind of section once (the keys of sections that are
// read only when present: materials, attachments and their geometries).
std::map<std::string, KeyLog::Key> keys_the_readers_accept() {
  std::map<std::string, KeyLog::Key> keys;
  KeyLog defaults;
  load_run_config(write("defaults.yaml", "fem: {}\n"), &defaults);
  merge(defaults, &keys);
  KeyLog sections;
  load_run_config(write("sections.yaml",
                        "mesh: {generate: fusiform}\n"
                        "materials: {muscle: {}}\n"
                        "attachments:\n"
                        "  origin: {plane: {point: [0, 0, 0], normal: [0, 0, 1], distance: 1}}\n"
                        "  insertion: {box: {min: [0, 0, 0], max: [1, 1, 1]}}\n"
                        "  extra: {sphere: {centre: [0, 0, 0], radius: 1}}\n"),
                  &sections);
  merge(sections, &keys);

  fs::copy_file(kSource / "config" / "paper.yaml", probe_dir() / "paper.yaml",
                fs::copy_options::overwrite_existing);
  KeyLog daemon;
  load_daemon_config(write("myofemd.yaml", "muscles:\n  - {name: m, emg_stream: s, mvc: 1}\n"),
                     &daemon);
  merge(daemon, &keys);
  // A hosted limb's keys (its limb config's own are docs/limb.md's).
  KeyLog limb;
  load_daemon_config(
      write("myofemd-limb.yaml",
            "limbs:\n  - {limb: " + (kSource / "config" / "limb-paper.yaml").string() +
                ", emg_stream: s, channels: [emg1, emg2], mvc_calibration: " +
                (kSource / "data" / "emg" / "agonist_antagonist.csv").string() + "}\n"),
      &limb);
  merge(limb, &keys);
  return keys;
}

struct Row {
  int line = 0;
  std::string default_cell;
};

// The rows of the reference's tables: `| `key` | default | ... |`, under "## Configuration
// reference" up to the next "## " heading.
std::map<std::string, Row> documented_keys() {
  std::ifstream in(kReference);
  EXPECT_TRUE(in) << kReference;
  std::map<std::string, Row> rows;
  bool inside = false;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (text.rfind("## ", 0) == 0) inside = text == "## Configuration reference";
    // A row: | `key` | default | ...
    if (!inside || text.rfind("| `", 0) != 0) continue;
    const size_t key_end = text.find('`', 3);
    const size_t cell_begin = text.find('|', key_end);
    const size_t cell_end = text.find('|', cell_begin + 1);
    if (key_end == std::string::npos || cell_end == std::string::npos) continue;
    const std::string key = text.substr(3, key_end - 3);
    const std::string cell = trimmed(text.substr(cell_begin + 1, cell_end - cell_begin - 1));
    EXPECT_TRUE(rows.emplace(key, Row{line, cell}).second)
        << kReference.string() << ":" << line << ": '" << key << "' has two rows";
  }
  return rows;
}

// A default cell that is exactly one `value` (else it is prose: "none", "the paper's", ...).
bool literal_default(const std::string& cell, std::string* value) {
  if (cell.size() < 2 || cell.front() != '`' || cell.back() != '`') return false;
  *value = cell.substr(1, cell.size() - 2);
  return value->find('`') == std::string::npos;
}

bool same_value(const std::string& documented, const std::string& code) {
  char* end_doc = nullptr;
  char* end_code = nullptr;
  const double a = std::strtod(documented.c_str(), &end_doc);
  const double b = std::strtod(code.c_str(), &end_code);
  if (!documented.empty() && !code.empty() && *end_doc == '\0' && *end_code == '\0')
    return std::abs(a - b) <= kDefaultRelativeTolerance * std::max(std::abs(a), std::abs(b));
  return documented == code;
}

TEST(ConfigReference, EveryKeyTheReadersAcceptHasARow) {
  const auto accepted = keys_the_readers_accept();
  const auto rows = documented_keys();
  ASSERT_GT(accepted.size(), 50u);  // the probes reached the sections
  std::ostringstream missing;
  for (const auto& [key, k] : accepted)
    if (!rows.count(key))
      missing << "| `" << key << "` | " << (k.defaulted ? "`" + k.default_value + "`" : "")
              << " | | " << k.type << " |\n";
  EXPECT_TRUE(missing.str().empty())
      << kReference.string() << " lacks rows for keys the readers accept:\n"
      << missing.str();
}

TEST(ConfigReference, EveryRowIsAKeyTheReadersAccept) {
  const auto accepted = keys_the_readers_accept();
  for (const auto& [key, row] : documented_keys())
    EXPECT_TRUE(accepted.count(key)) << kReference.string() << ":" << row.line << ": '" << key
                                     << "' is no key the readers accept";
}

TEST(ConfigReference, LiteralDefaultsAreTheReadersDefaults) {
  const auto accepted = keys_the_readers_accept();
  int checked = 0;
  for (const auto& [key, row] : documented_keys()) {
    std::string value;
    if (!literal_default(row.default_cell, &value)) continue;
    const auto k = accepted.find(key);
    if (k == accepted.end()) continue;  // the test above names it
    EXPECT_TRUE(k->second.defaulted)
        << kReference.string() << ":" << row.line << ": '" << key << "' documents the default `"
        << value << "` but the reader never reads it while absent: write the default as prose";
    if (!k->second.defaulted) continue;
    ++checked;
    EXPECT_TRUE(same_value(value, k->second.default_value))
        << kReference.string() << ":" << row.line << ": '" << key << "' documents `" << value
        << "`, the reader keeps " << k->second.default_value;
  }
  EXPECT_GT(checked, 40);  // most defaults are literal values, and so checked
}

}  // namespace
}  // namespace myofem::io
