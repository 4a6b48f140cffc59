#include "io/model_files.h"

#include <filesystem>
#include <memory>
#include <stdexcept>

#include "bodies/registry.h"
#include "io/frd_io.h"
#include "io/model_io.h"
#include "io/modes_file_io.h"
#include "model/modes_data.h"

namespace flexmbd::io {

std::string directoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

namespace {
// The file's text, "" when it does not exist; throws std::runtime_error above the size limit
// of modes files.
std::string readIfPresent(const std::string& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return "";
  const auto bytes = std::filesystem::file_size(file, ec);
  if (!ec && bytes > kMaxModesFileBytes) {
    throw std::runtime_error(file + ": " + std::to_string(bytes) + " bytes; files of at most " +
                             std::to_string(kMaxModesFileBytes >> 20) + " MB are read");
  }
  return readFile(file);
}

// The file name without its directory.
std::string baseName(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// A modes file of any kind (by extension): a CalculiX .frd (with the job's .dof, .sti and .mas
// beside it when they exist), else JSON (matrices given as file names are read relative to it).
std::vector<spec::Issue> parseAnyModesFile(const std::string& file, const std::string& text,
                                           const spec::Body& b, spec::ModesData& data) {
  const std::string name = baseName(file);
  if (name.size() > 4 && name.compare(name.size() - 4, 4, ".frd") == 0) {
    const std::string stem = file.substr(0, file.size() - 4);
    const std::string short_stem = name.substr(0, name.size() - 4);
    CalculixMatrixFiles m;
    m.dof = readIfPresent(stem + ".dof");
    m.sti = readIfPresent(stem + ".sti");
    m.mas = readIfPresent(stem + ".mas");
    m.dof_name = short_stem + ".dof";
    m.sti_name = short_stem + ".sti";
    m.mas_name = short_stem + ".mas";
    return modesDataFromFrd(text, name, b.material.density, m, data);
  }
  const std::string dir = directoryOf(file);
  return parseModesFile(text, data, [&dir](const std::string& relative) {
    return readFile(relative.front() == '/' ? relative : dir + "/" + relative);
  });
}

// True when the body's formulation reads a modes file (its descriptor lists the key).
bool readsModesFile(const spec::Body& b) {
  const FormulationDescriptor* f = formulationOf(b);
  return f && f->reads(b.type, "modes_file");
}
}  // namespace

std::vector<spec::Issue> loadReferencedFiles(spec::Model& model, const std::string& base_dir) {
  std::vector<spec::Issue> issues;
  for (spec::Body& b : model.bodies) {
    spec::Formulation& f = b.formulation;
    if (f.modes_file.empty() || f.modes_data || !readsModesFile(b)) continue;
    const std::string where = b.path + ".formulation.modes_file";
    const std::string file =
        f.modes_file.front() == '/' ? f.modes_file : base_dir + "/" + f.modes_file;
    std::error_code ec;
    const auto bytes = std::filesystem::file_size(file, ec);
    if (!ec && bytes > kMaxModesFileBytes) {
      issues.push_back({where, f.modes_file + ": " + std::to_string(bytes) + " bytes; modes files of at most " +
                                   std::to_string(kMaxModesFileBytes >> 20) + " MB are read"});
      continue;
    }
    std::string text;
    try {
      text = readFile(file);
    } catch (const std::exception& e) {
      issues.push_back({where, e.what()});
      continue;
    }
    auto data = std::make_shared<spec::ModesData>();
    std::vector<spec::Issue> inner;
    try {
      inner = parseAnyModesFile(file, text, b, *data);
    } catch (const std::exception& e) {
      inner = {{"", e.what()}};
    }
    for (const spec::Issue& i : inner)
      issues.push_back({where, f.modes_file + ": " + (i.path.empty() ? "" : i.path + ": ") +
                                   i.message});
    if (inner.empty()) f.modes_data = data;
  }
  return issues;
}

}  // namespace flexmbd::io
