// The ParaView files' checker (tests/io/vtk_check.py, run by Debian's /usr/bin/python3 with
// python3-vtk9 and python3-meshio) from a test, and its arguments for a model's sensors.
#pragma once

#include <sys/wait.h>

#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

#include "model/compile.h"
#include "model/spec.h"

namespace flexmbd::test {

struct VtkChecked {
  int code = -1;    // the checker's exit status: 0 every check held, 1 one failed
  std::string out;  // its JSON line of what it measured, or its error
};

// Runs the checker on `args` ("PVD CSV [options]", tests/io/vtk_check.py).
inline VtkChecked checkVtk(const std::string& args) {
  const std::string cmd = "/usr/bin/python3 " + std::string(FLEXMBD_MODELS_DIR) +
                          "/../tests/io/vtk_check.py " + args + " 2>&1";
  VtkChecked r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (size_t n = fread(buf, 1, sizeof buf, p)) r.out.append(buf, n);
  const int st = pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// " OPTION SENSOR BODY X Y Z": a sensor of `m` and the world position at t = 0 of its point
// (the reference the checker finds the file's point by). Throws for an unknown sensor.
inline std::string sensorArg(const std::string& option, const spec::Model& m,
                             const std::string& name) {
  for (const auto& s : m.sensors)
    if (s.name == name) {
      const Eigen::Vector3d p = resolvePoint(m, s.at, Eigen::Matrix3d::Identity(), nullptr).p_W;
      std::ostringstream o;
      o.precision(17);
      o << " " << option << " " << name << " " << s.at.body << " " << p.x() << " " << p.y() << " "
        << p.z();
      return o.str();
    }
  throw std::invalid_argument("no sensor " + name);
}

}  // namespace flexmbd::test
