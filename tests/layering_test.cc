// The layers of docs/architecture.md, as the build declares them (slung_add_layer in the
// top-level CMakeLists.txt): every #include of every source file in a layer's folder names a
// header of that layer or of a layer it links, and the guarded external libraries (yaml-cpp,
// the optimisers, CLI11, MPI) appear only in the layers that declare them.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "slung_source_paths.h"

namespace slung {
namespace {

namespace fs = std::filesystem;

struct Layer {
  std::set<std::string> layers;   // the layers it may include (itself too)
  std::set<std::string> headers;  // the guarded external header families it may include
};

std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::stringstream stream(text);
  std::string part;
  while (std::getline(stream, part, separator)) {
    if (!part.empty()) parts.push_back(part);
  }
  return parts;
}

// SLUNG_LAYERS is "name:lower,layers:header,families|..." from the build.
std::map<std::string, Layer> DeclaredLayers() {
  std::map<std::string, Layer> layers;
  for (const std::string& entry : Split(SLUNG_LAYERS, '|')) {
    std::vector<std::string> fields;  // name, layers, headers; empty fields kept
    std::stringstream stream(entry);
    for (std::string f; std::getline(stream, f, ':');) fields.push_back(f);
    fields.resize(3);
    Layer layer;
    for (const std::string& l : Split(fields[1], ',')) layer.layers.insert(l);
    for (const std::string& h : Split(fields[2], ',')) layer.headers.insert(h);
    layer.layers.insert(fields[0]);
    layers[fields[0]] = layer;
  }
  return layers;
}

// The guarded family of an angle-bracket include, or "" for any other header.
std::string HeaderFamily(const std::string& header) {
  static const std::vector<std::pair<std::regex, std::string>> families = {
      {std::regex("^yaml-cpp/"), "yaml-cpp"},
      {std::regex("^nlopt"), "nlopt"},
      {std::regex("^(coin/|Ip[A-Z])"), "ipopt"},
      {std::regex("^CLI/"), "cli11"},
      {std::regex("^mpi"), "mpi"},
      {std::regex("^csdp/"), "csdp"},
  };
  for (const auto& [pattern, family] : families) {
    if (std::regex_search(header, pattern)) return family;
  }
  return "";
}

struct Violation {
  std::string file;
  std::string include;
};

std::vector<Violation> Violations(const std::map<std::string, Layer>& layers) {
  static const std::regex include_line(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  std::vector<Violation> violations;
  for (const auto& [name, layer] : layers) {
    const fs::path folder = fs::path(SLUNG_SOURCE_DIR) / name;
    for (const auto& entry : fs::recursive_directory_iterator(folder)) {
      const std::string ext = entry.path().extension().string();
      if (ext != ".h" && ext != ".cc") continue;
      std::ifstream in(entry.path());
      std::string line;
      while (std::getline(in, line)) {
        std::smatch m;
        if (!std::regex_search(line, m, include_line)) continue;
        const std::string header = m[2];
        bool allowed = true;
        if (m[1] == "\"") {
          const std::string top = header.substr(0, header.find('/'));
          allowed = !layers.count(top) || layer.layers.count(top);
        } else {
          const std::string family = HeaderFamily(header);
          allowed = family.empty() || layer.headers.count(family);
        }
        if (!allowed) {
          violations.push_back({fs::relative(entry.path(), SLUNG_SOURCE_DIR).string(), header});
        }
      }
    }
  }
  return violations;
}

TEST(LayeringTest, TheBuildDeclaresEveryLayerFolder) {
  const auto layers = DeclaredLayers();
  for (const char* name : {"common", "systems", "analysis", "config", "closed_loop", "stability",
                           "design", "campaigns", "reports", "apps"}) {
    EXPECT_TRUE(layers.count(name)) << name;
    EXPECT_TRUE(fs::is_directory(fs::path(SLUNG_SOURCE_DIR) / name)) << name;
  }
  // The bottom of the stack: nothing below common, and systems sees only common.
  EXPECT_EQ(layers.at("common").layers, std::set<std::string>{"common"});
  EXPECT_EQ(layers.at("systems").layers, (std::set<std::string>{"common", "systems"}));
  EXPECT_TRUE(layers.at("systems").headers.empty());
}

TEST(LayeringTest, DeclaredLayersFormADag) {
  const auto layers = DeclaredLayers();
  // Depth-first search for a cycle through the "may include" relation.
  std::map<std::string, int> state;  // 0 unvisited, 1 on the stack, 2 done
  std::function<bool(const std::string&)> cyclic = [&](const std::string& n) {
    if (state[n] == 1) return true;
    if (state[n] == 2) return false;
    state[n] = 1;
    for (const std::string& m : layers.at(n).layers) {
      if (m != n && layers.count(m) && cyclic(m)) return true;
    }
    state[n] = 2;
    return false;
  };
  for (const auto& [name, layer] : layers) EXPECT_FALSE(cyclic(name)) << name;
}

TEST(LayeringTest, NoHeaderIncludesALayerAboveIt) {
  for (const Violation& v : Violations(DeclaredLayers())) {
    ADD_FAILURE() << v.file << " includes " << v.include
                  << ", which its layer may not use (docs/architecture.md)";
  }
}

// The files under `folder` (relative to the source tree) with an #include matching `pattern`.
std::vector<std::string> FilesIncluding(const std::string& folder, const std::regex& pattern) {
  std::vector<std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(fs::path(SLUNG_SOURCE_DIR) / folder)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".h" && ext != ".cc") continue;
    std::ifstream in(entry.path());
    std::string line;
    while (std::getline(in, line)) {
      if (std::regex_search(line, pattern)) {
        files.push_back(fs::relative(entry.path(), SLUNG_SOURCE_DIR).string());
        break;
      }
    }
  }
  return files;
}

TEST(LayeringTest, YamlCppStaysInsideConfig) {
  // config's public headers do not include yaml-cpp (only config/internal/ does), and no file
  // outside config/ includes config/internal/.
  const std::regex yaml(R"(^\s*#\s*include\s*<yaml-cpp/)");
  for (const std::string& file : FilesIncluding("config", yaml)) {
    const bool internal = file.rfind("config/internal/", 0) == 0;
    EXPECT_TRUE(internal || file.size() < 3 || file.substr(file.size() - 3) == ".cc") << file;
  }
  const std::regex internal(R"(^\s*#\s*include\s*"config/internal/)");
  for (const auto& [name, layer] : DeclaredLayers()) {
    if (name == "config") continue;
    EXPECT_THAT(FilesIncluding(name, internal), ::testing::IsEmpty()) << name;
  }
  EXPECT_THAT(FilesIncluding("config", internal), ::testing::Not(::testing::IsEmpty()));
}

TEST(LayeringTest, TheCheckFindsAnUpwardInclude) {
  // The same check on a table that forbids config to see systems, which it uses: the
  // violations are found, and only in config/.
  auto layers = DeclaredLayers();
  layers.at("config").layers = {"config"};
  const auto violations = Violations(layers);
  EXPECT_THAT(violations, ::testing::Not(::testing::IsEmpty()));
  for (const Violation& v : violations) EXPECT_EQ(v.file.rfind("config/", 0), 0u) << v.file;
  // And the guarded families: config may not use yaml-cpp in this table.
  layers = DeclaredLayers();
  layers.at("config").headers.clear();
  bool yaml_found = false;
  for (const Violation& v : Violations(layers)) yaml_found |= v.include.rfind("yaml-cpp/", 0) == 0;
  EXPECT_TRUE(yaml_found);
}

}  // namespace
}  // namespace slung
