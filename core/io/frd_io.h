// CalculiX results (.frd, ASCII) as a modes file (docs/modes-file.md): the nodes and elements
// of the mesh and the eigenmodes of a `*FREQUENCY` step (`*NODE FILE` with U), and, when the
// job also wrote them (`*FREQUENCY, SOLVER=MATRIXSTORAGE`), its stiffness and mass matrices
// (.sti, .mas, with the .dof map). No JSON here.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "model/modes_data.h"
#include "model/spec.h"

namespace flexmbd::io {

// What is read from a .frd file.
struct FrdMesh {
  struct Element {
    int id = 0;
    int type = 0;            // frd element type: 1 he8, 4 he20 (others are kept, not lumped)
    std::vector<int> nodes;  // indices into node_ids, in the .frd's order
    int line = 0;            // of its " -1" record
  };
  struct Mode {
    int number = 0;             // 1PMODE
    double frequency_hz = 0.0;  // from the 100CL record (cycles per time)
    int line = 0;               // of the 100CL record
    std::vector<std::array<double, 3>> displacement;  // per node (index as node_ids)
  };
  std::vector<int> node_ids;                     // CalculiX node numbers, in file order
  std::vector<std::array<double, 3>> positions;  // m, as in the .inp
  std::vector<Element> elements;
  std::vector<Mode> modes;  // the DISP blocks of modal steps, in file order
};

// Parses the text of a .frd file: the node block (2C), the element block (3C) and every
// DISP result block that belongs to a mode (preceded by 1PMODE). Short and long records are
// read; binary .frd files are refused. Returns every problem (at most 20), path "line N"
// (from 1) or "" for the file as a whole: no nodes, no elements, no modes, records cut short,
// numbers that are not numbers, elements or results naming unknown nodes, a mode with no
// displacement at some node. Does not throw.
std::vector<spec::Issue> parseFrd(const std::string& text, FrdMesh& out);

// Lumped node masses (kg) of the mesh's elements for `density` (kg/m^3): every element's mass
// (density times its volume, Gauss quadrature of the isoparametric map) spread over its nodes
// in proportion to the diagonal of its consistent mass matrix (HRZ lumping: all masses > 0,
// the total exact). Element types: he8 (C3D8, C3D8R, C3D8I) and he20 (C3D20, C3D20R); others,
// and an element turned inside out, are issues at the element's line. One mass per node.
std::vector<spec::Issue> lumpedNodeMasses(const FrdMesh& mesh, double density,
                                          std::vector<double>& masses);

// The text of the files of a CalculiX job besides the .frd, empty when absent.
struct CalculixMatrixFiles {
  std::string dof, sti, mas;  // contents
  std::string dof_name, sti_name, mas_name;  // for messages ("beam.dof")
};

// The modes file a modal body gets from a CalculiX job: the nodes used by elements (in file
// order, path "node 17"), their lumped masses (from the .mas diagonal scaled to the total mass
// when the matrices are given, else lumpedNodeMasses with `density`), the frd's modes (path
// "mode 7 (line 9127)"; translations only, `solid` set), and with the matrices
// solid_stiffness and solid_mass over the node translations. `file` names the .frd in the
// description. Problems are issues with the path "line N" of the .frd, or "beam.sti: line N".
std::vector<spec::Issue> modesDataFromFrd(const std::string& frd_text, const std::string& file,
                                          double density, const CalculixMatrixFiles& matrices,
                                          spec::ModesData& out);

}  // namespace flexmbd::io
