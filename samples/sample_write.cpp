// Writes the sample spacecraft to disk: one OBJ per part and the TOML model, each via a temporary file + rename.
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "geometry/error.hpp"
#include "samples/sample.hpp"

namespace facetray {

namespace fs = std::filesystem;

namespace {

// Buffers text and hands it to the stream in 1 MiB pieces: the largest OBJ is about a gigabyte.
class ChunkedWriter {
 public:
  explicit ChunkedWriter(std::ostream& out) : out_(out) { buf_.reserve(kChunk + 256); }
  ~ChunkedWriter() { flush(); }
  void text(std::string_view s) {
    buf_.append(s);
    if (buf_.size() >= kChunk) flush();
  }
  void number(double v) {
    char tmp[32];
    // 12 significant digits: sub-picometre on a metre-sized part, and the same text on every platform.
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v, std::chars_format::general, 12);
    buf_.append(tmp, r.ptr);
  }
  void integer(uint64_t v) {
    char tmp[24];
    const auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    buf_.append(tmp, r.ptr);
  }
  void flush() {
    out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
  }

 private:
  static constexpr size_t kChunk = 1 << 20;
  std::ostream& out_;
  std::string buf_;
};

void write_obj(std::ostream& out, const SamplePart& part, const std::string& model_file) {
  const SampleMesh& m = part.mesh;
  ChunkedWriter w(out);
  w.text("# facetray sample spacecraft, part '" + part.name + "': ");
  w.integer(m.size());
  w.text(m.closed ? " triangles, closed, wound outward\n" : " triangles, open surface, front = counter-clockwise side\n");
  w.text("# metres, in the part's own frame; " + model_file + " places it by `translate`\no " + part.name + "\n");
  for (const Eigen::Vector3d& v : m.vertices) {
    w.text("v ");
    w.number(v.x());
    w.text(" ");
    w.number(v.y());
    w.text(" ");
    w.number(v.z());
    w.text("\n");
  }
  int current = -1;
  for (size_t t = 0; t < m.triangles.size(); ++t) {
    if (m.group[t] != current) {
      current = m.group[t];
      w.text("usemtl " + m.groups[current] + "\n");
    }
    w.text("f ");
    w.integer(m.triangles[t][0] + 1ull);  // OBJ indices are 1-based
    w.text(" ");
    w.integer(m.triangles[t][1] + 1ull);
    w.text(" ");
    w.integer(m.triangles[t][2] + 1ull);
    w.text("\n");
  }
}

// Writes `target` through a temporary file in the same folder, so a reader never sees a partial file.
template <class Body>
void write_atomically(const fs::path& target, Body&& body) {
  const fs::path tmp = target.parent_path() / ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(located(target.string(), 0, std::string("cannot write: ") + std::strerror(errno)));
    try {
      body(out);
      out.flush();
    } catch (...) {
      out.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw;
    }
    if (!out) {
      out.close();
      std::error_code ec;
      fs::remove(tmp, ec);
      throw std::runtime_error(located(target.string(), 0, "write failed (disk full?)"));
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ignore;
    fs::remove(tmp, ignore);
    throw InputError(located(target.string(), 0, "cannot replace: " + ec.message()));
  }
}

// Refuses a non-folder `dir` and, without `force`, any existing output; then creates `dir`.
void prepare_folder(const fs::path& dir, const std::vector<fs::path>& outputs, bool force) {
  if (dir.empty()) throw InputError("sample: the output folder name is empty");
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(located(dir.string(), 0, "exists and is not a folder"));
  if (!force)
    for (const fs::path& p : outputs)
      if (fs::exists(p, ec)) throw InputError(located(p.string(), 0, "already exists; pass --force to overwrite"));
  fs::create_directories(dir, ec);
  if (ec) throw InputError(located(dir.string(), 0, "cannot create folder: " + ec.message()));
}

void write_text(const fs::path& target, const std::string& text) {
  write_atomically(target,
                   [&](std::ostream& out) { out.write(text.data(), static_cast<std::streamsize>(text.size())); });
}

}  // namespace

fs::path write_sample(const fs::path& dir, const SampleOptions& options, bool force) {
  const SampleResolution res = plan_sample_resolution(options.target_triangles);  // validates the count first
  const fs::path model = dir / "sample-sat.toml";
  std::vector<fs::path> outputs = {model};
  for (const std::string& name : sample_component_names()) outputs.push_back(dir / (name + ".obj"));
  prepare_folder(dir, outputs, force);

  // One part in memory at a time keeps the peak at the largest part (the bus) even at 20 million triangles.
  for (const std::string& name : sample_component_names()) {
    const SamplePart part = build_sample_part(name, res);
    write_atomically(dir / (name + ".obj"), [&](std::ostream& out) { write_obj(out, part, "sample-sat.toml"); });
  }
  // The model file goes last: once it exists, every mesh it names is complete.
  write_text(model, sample_model_toml(res));
  return model;
}

fs::path write_sample_files(const fs::path& dir, const std::string& model_file, const std::string& model_text,
                            const std::vector<SamplePart>& parts,
                            const std::vector<std::pair<std::string, std::string>>& texts, bool force) {
  const fs::path model = dir / model_file;
  std::vector<fs::path> outputs = {model};
  for (const SamplePart& p : parts) outputs.push_back(dir / (p.name + ".obj"));
  for (const auto& t : texts) outputs.push_back(dir / t.first);
  prepare_folder(dir, outputs, force);
  for (const SamplePart& p : parts)
    write_atomically(dir / (p.name + ".obj"), [&](std::ostream& out) { write_obj(out, p, model_file); });
  for (const auto& [name, text] : texts) write_text(dir / name, text);
  write_text(model, model_text);  // last: once it exists, every file it names is complete
  return model;
}

}  // namespace facetray
