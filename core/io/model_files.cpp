#include "io/model_files.h"

#include <filesystem>
#include <memory>

#include "bodies/registry.h"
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
    const std::vector<spec::Issue> inner = parseModesFile(text, *data);
    for (const spec::Issue& i : inner)
      issues.push_back({where, f.modes_file + ": " + (i.path.empty() ? "" : i.path + ": ") +
                                   i.message});
    if (inner.empty()) f.modes_data = data;
  }
  return issues;
}

}  // namespace flexmbd::io
