#include "io/vtk_writer.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

#include "io/csv.h"

namespace flexmbd::io {

namespace {

// <DataArray ...> opening tag (ASCII); `components` 0: the attribute left out.
void openArray(std::string& out, const char* type, const char* name, int components,
               std::size_t tuples = 0) {
  out += "<DataArray type=\"";
  out += type;
  out += "\" Name=\"";
  out += name;
  out += '"';
  if (components > 0) out += " NumberOfComponents=\"" + std::to_string(components) + '"';
  if (tuples > 0) out += " NumberOfTuples=\"" + std::to_string(tuples) + '"';
  out += " format=\"ascii\">\n";
}

void closeArray(std::string& out) { out += "\n</DataArray>\n"; }

void vectors(std::string& out, const char* name, const std::vector<Vec3>& v) {
  openArray(out, "Float64", name, 3);
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) out += '\n';
    for (int c = 0; c < 3; ++c) {
      if (c) out += ' ';
      appendNumber(out, v[i][c]);
    }
  }
  closeArray(out);
}

template <class T>
void integers(std::string& out, const char* type, const char* name, const std::vector<T>& v) {
  openArray(out, type, name, 0);
  for (size_t i = 0; i < v.size(); ++i) {
    if (i) out += (i % 20 == 0) ? '\n' : ' ';
    out += std::to_string(static_cast<long>(v[i]));
  }
  closeArray(out);
}

// A name inside an XML comment: control characters as ' ', and no "--" (which ends none but
// is not allowed in one).
std::string commentText(const std::string& name) {
  std::string out;
  for (char c : name) {
    if (c == '-' && !out.empty() && out.back() == '-') out += ' ';
    out += static_cast<unsigned char>(c) < 0x20 ? ' ' : c;
  }
  if (!out.empty() && out.back() == '-') out += ' ';
  return out;
}

// The names the `body` and `joint` arrays index, in a comment (string arrays would keep
// meshio from reading the file).
void namesComment(std::string& out, const VtkScene& scene) {
  out += "<!-- flexmbd (docs/paraview.md): the indices of the body and joint arrays\n";
  for (size_t i = 0; i < scene.bodyNames().size(); ++i)
    out += "body " + std::to_string(i) + ": " + commentText(scene.bodyNames()[i]) + "\n";
  for (size_t i = 0; i < scene.jointNames().size(); ++i)
    out += "joint " + std::to_string(i) + ": " + commentText(scene.jointNames()[i]) + "\n";
  out += "-->\n";
}

}  // namespace

std::string vtuText(const VtkScene& scene, double t, const VtkPointValues& values) {
  std::string out;
  out.reserve(100 * scene.points() + 20 * scene.connectivity().size() + 4096);
  out += "<?xml version=\"1.0\"?>\n";
  namesComment(out, scene);
  out +=
      "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      "<UnstructuredGrid>\n<FieldData>\n";
  openArray(out, "Float64", "TimeValue", 0, 1);
  appendNumber(out, t);
  closeArray(out);
  out += "</FieldData>\n<Piece NumberOfPoints=\"" + std::to_string(scene.points()) +
         "\" NumberOfCells=\"" + std::to_string(scene.cells()) + "\">\n";
  out += "<PointData Vectors=\"displacement\" Scalars=\"body\">\n";
  vectors(out, "displacement", values.displacement);
  vectors(out, "velocity", values.velocity);
  integers(out, "Int32", "body", scene.pointBody());
  out += "</PointData>\n<CellData Scalars=\"body\">\n";
  integers(out, "Int32", "body", scene.cellBody());
  integers(out, "Int32", "joint", scene.cellJoint());
  out += "</CellData>\n<Points>\n";
  vectors(out, "Points", values.position);
  out += "</Points>\n<Cells>\n";
  integers(out, "Int64", "connectivity", scene.connectivity());
  integers(out, "Int64", "offsets", scene.offsets());
  integers(out, "UInt8", "types", scene.cellTypes());
  out += "</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
  return out;
}

std::string pvdText(const std::vector<double>& times, const std::vector<std::string>& files) {
  if (times.size() != files.size()) throw std::invalid_argument("pvdText: one time per file");
  std::string out =
      "<?xml version=\"1.0\"?>\n"
      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n<Collection>\n";
  for (size_t i = 0; i < files.size(); ++i) {
    out += "<DataSet timestep=\"";
    appendNumber(out, times[i]);
    out += "\" group=\"\" part=\"0\" file=\"" + files[i] + "\"/>\n";
  }
  out += "</Collection>\n</VTKFile>\n";
  return out;
}

std::string vtkStem(const std::string& name) {
  std::string out;
  for (char c : name) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                      c == '.' || c == '_' || c == '-';
    out += keep ? c : '_';
    if (out.size() == 80) break;
  }
  if (out.empty() || out == "." || out == "..") return "model";
  return out;
}

std::string vtuFileName(const std::string& stem, std::size_t i) {
  char digits[32];
  std::snprintf(digits, sizeof digits, "%06zu", i);
  return stem + "_" + digits + ".vtu";
}

VtkSeriesWriter::VtkSeriesWriter(const VtkScene& scene, const std::string& dir,
                                 const std::string& stem)
    : scene_(scene), dir_(dir), stem_(stem) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir))
    throw std::runtime_error("cannot make the folder " + dir +
                             (ec ? ": " + ec.message() : std::string(": not a folder")));
  pvd_ = (fs::path(dir) / (stem + ".pvd")).string();
}

void VtkSeriesWriter::write(double t, const VecX& q, const VecX& v) {
  scene_.evaluate(q, v, values_);
  const std::string name = vtuFileName(stem_, times_.size());
  const std::string path = (std::filesystem::path(dir_) / name).string();
  const std::string text = vtuText(scene_, t, values_);
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  f.close();
  if (!f) throw std::runtime_error("cannot write " + path);
  bytes_ += text.size();
  times_.push_back(t);
  files_.push_back(name);
}

void VtkSeriesWriter::finish() {
  const std::string text = pvdText(times_, files_);
  std::ofstream f(pvd_, std::ios::binary | std::ios::trunc);
  f << text;
  f.close();
  if (!f) throw std::runtime_error("cannot write " + pvd_);
  bytes_ += text.size();
}

}  // namespace flexmbd::io
