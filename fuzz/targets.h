// The bodies of the libFuzzer harnesses (fuzz/harness.cpp), one per input surface, shared with
// the regression test of the normal build (tests/fuzz/test_fuzz_regressions.cpp) so that a
// saved input replays exactly what the fuzzer ran. Each takes raw bytes, runs them through the
// code that handles that input in flexmbd, checks what must hold whatever the input, and says
// whether the input was accepted. A broken check throws Violation; any other exception that
// escapes is a bug too (the code under test documents that it does not throw).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace flexmbd::fuzz {

// What must hold did not (the message says what).
struct Violation : std::logic_error {
  using std::logic_error::logic_error;
};

struct Outcome {
  bool accepted = false;  // the input was valid (a model loaded, a request got a 2xx, ...)
  std::string detail;     // the first problem reported, or the reply's status line (rest)
};

// Model JSON text -> validation -> compile (loadModel, modes files relative to models/, a
// size limit of 32 MB); a loaded model is written back (io::writeModel) and must load again.
Outcome model(const std::uint8_t* data, std::size_t size);
// A modes file (io::parseModesFile); a valid one is turned into a modal basis of 2 modes
// (basisFromModesData, whose std::invalid_argument is an answer, not a bug).
Outcome modes(const std::uint8_t* data, std::size_t size);
// A CalculiX .frd (io::modesDataFromFrd, density 7850 kg/m^3, no matrices); a valid one is
// turned into a modal basis of 1 mode of a 1 m beam (basisFromModesData, whose
// std::invalid_argument is an answer, not a bug), and the point at s = 0 is asked for.
Outcome frd(const std::uint8_t* data, std::size_t size);
// An expression of t (Expression::check, then compile, copy, assign, evaluate and
// differentiate at a few times); texts longer than the reader accepts are skipped.
Outcome expression(const std::uint8_t* data, std::size_t size);
// CSV of a trade-off reference (io::readCsv); rows read are written back (CsvWriter) and must
// read back to the same numbers.
Outcome csv(const std::uint8_t* data, std::size_t size);
// One raw HTTP request (method line, headers, body) over loopback TCP to a real RestServer,
// started on the first call in this process with a temporary models folder: the server must
// answer or close, stay up, and no file may appear outside its models folder.
Outcome rest(const std::uint8_t* data, std::size_t size);
// A WebSocket control message (server::parseControl).
Outcome stream(const std::uint8_t* data, std::size_t size);

}  // namespace flexmbd::fuzz
