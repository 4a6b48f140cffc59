#include "vtk_archive.h"

#include <cstring>
#include <stdexcept>

#include "io/vtk_writer.h"
#include "scene.h"

namespace flexmbd::server {

namespace {

// `value` in octal, `width - 1` digits and a NUL, at `field` (tar's numeric fields). Throws
// std::invalid_argument for a value that does not fit.
void octal(char* field, int width, unsigned long long value) {
  field[width - 1] = '\0';
  for (int i = width - 2; i >= 0; --i, value >>= 3) field[i] = static_cast<char>('0' + (value & 7));
  if (value != 0) throw std::invalid_argument("tar: a number too large for its field");
}

}  // namespace

std::string tarHeader(const std::string& name, std::size_t size, std::time_t mtime) {
  if (name.empty() || name.size() >= 100)
    throw std::invalid_argument("tar: a name of 1 to 99 bytes, not '" + name + "'");
  char h[512] = {};
  std::memcpy(h, name.data(), name.size());  // name: offset 0, 100 bytes
  octal(h + 100, 8, 0644);                   // mode
  octal(h + 108, 8, 0);                      // uid
  octal(h + 116, 8, 0);                      // gid
  octal(h + 124, 12, size);                  // size
  octal(h + 136, 12, static_cast<unsigned long long>(mtime < 0 ? 0 : mtime));
  h[156] = '0';                      // a regular file
  std::memcpy(h + 257, "ustar", 6);  // magic "ustar\0", version "00"
  std::memcpy(h + 263, "00", 2);
  // Checksum: the sum of the header's bytes with its own field as spaces; six digits, NUL, space.
  std::memset(h + 148, ' ', 8);
  unsigned sum = 0;
  for (unsigned char c : h) sum += c;
  octal(h + 148, 7, sum);
  h[155] = ' ';
  return std::string(h, sizeof h);
}

std::string tarPadding(std::size_t size) { return std::string((512 - size % 512) % 512, '\0'); }

VtkArchive::VtkArchive(const spec::Model& spec, std::vector<Frame> frames, const std::string& stem)
    : scene_(spec), frames_(std::move(frames)), stem_(stem), mtime_(std::time(nullptr)) {
  const std::size_t n = static_cast<std::size_t>(scene_.coordinates());
  for (const Frame& f : frames_)
    if (!f.bytes || f.bytes->size() != frameBytes(static_cast<long>(n)) || !f.v || f.v->size() != n)
      throw std::invalid_argument("a frame does not fit the model's " + std::to_string(n) +
                                  " coordinates");
}

bool VtkArchive::next(std::string& piece) {
  const std::size_t count = frames_.size();
  std::string name, content;
  if (at_ == 0) {
    std::vector<double> times;
    std::vector<std::string> files;
    for (std::size_t i = 0; i < count; ++i) {
      times.push_back(frames_[i].t);
      files.push_back(io::vtuFileName(stem_, i));
    }
    name = stem_ + ".pvd";
    content = io::pvdText(times, files);
  } else if (at_ <= count) {
    // q from the frame's float32 (after its header), v from its own.
    const Frame& f = frames_[at_ - 1];
    const long n = scene_.coordinates();
    VecX q(n), v(n);
    for (long i = 0; i < n; ++i) {
      float x;
      std::memcpy(&x, f.bytes->data() + kFrameHeaderBytes + 4 * i, 4);
      q[i] = x;
      v[i] = (*f.v)[i];
    }
    scene_.evaluate(q, v, values_);
    name = io::vtuFileName(stem_, at_ - 1);
    content = io::vtuText(scene_, f.t, values_);
  } else if (at_ == count + 1) {
    piece.assign(1024, '\0');  // the end: two zero blocks
    ++at_;
    return true;
  } else {
    return false;
  }
  ++at_;
  piece = tarHeader(name, content.size(), mtime_) + content + tarPadding(content.size());
  return true;
}

}  // namespace flexmbd::server
