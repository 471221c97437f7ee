// Checkpoint files of the table builder: a little-endian binary dump with a trailing FNV-1a 64 digest.
#include "builder/checkpoint.hpp"

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "builder/binary_file.hpp"
#include "tables/builder_files.hpp"
#include "tables/input_error.hpp"

namespace facetray {

namespace fs = std::filesystem;

namespace {



}  // namespace

uint64_t write_checkpoint(const fs::path& path, const CheckpointHeader& h, const std::atomic<uint8_t>* done,
                          const float* values) {
  // One snapshot of the flags decides both what is marked done and which values are copied.
  std::vector<uint8_t> flags(h.unique);
  uint64_t n_done = 0;
  for (uint64_t u = 0; u < h.unique; ++u) {
    flags[u] = done[u].load(std::memory_order_acquire) ? 1 : 0;
    n_done += flags[u];
  }
  const size_t c = h.channels.size();
  ByteWriter w;
  w.b.reserve(256 + h.unique * (1 + 4 * c));
  w.raw(kCheckpointMagic, 8);
  w.u32(kCheckpointFormatVersion);
  write_identity(w, h);
  w.str(h.scope);
  w.u64(n_done);
  w.raw(flags.data(), flags.size());
  const std::vector<float> zeros(c, 0.0f);
  for (uint64_t u = 0; u < h.unique; ++u) w.raw(flags[u] ? values + u * c : zeros.data(), 4 * c);
  w.u64(fnv1a64(w.b.data(), w.b.size()));
  write_atomically(path, w.b, "checkpoint");
  return n_done;
}

Checkpoint read_checkpoint(const fs::path& path) {
  return read_checkpoint_bytes(read_whole_file(path, "checkpoint"), path.string());
}

Checkpoint read_checkpoint_bytes(const std::string& bytes, const std::string& file) {
  const std::string corrupt = file + ": checkpoint is truncated or corrupted (delete it and rebuild)";
  if (bytes.size() < 8 + 8 || std::memcmp(bytes.data(), kCheckpointMagic, 8) != 0)
    throw InputError(file + ": not a facetray checkpoint (bad magic number)");
  verify_digest(bytes, corrupt);

  ByteReader r{bytes, corrupt, 8};
  const uint32_t version = r.u32();
  if (version != 1 && version != kCheckpointFormatVersion)
    throw InputError(file + ": checkpoint format version " + std::to_string(version) + " (this facetray reads 1 to " +
                     std::to_string(kCheckpointFormatVersion) + "); delete it and rebuild");
  Checkpoint cp;
  CheckpointHeader& h = cp.header;
  static_cast<TableIdentity&>(h) = read_identity(r);
  const uint64_t c = h.channels.size();
  if (version >= 2) h.scope = r.str();
  const uint64_t n_done = r.u64();
  // The remaining bytes must be exactly the flags, the values and the digest.
  if (r.left() < 8) throw InputError(corrupt);  // the digest's 8 bytes follow; never an unsigned underflow
  const uint64_t rest = r.left() - 8;
  const uint64_t per = 1 + 4 * uint64_t(c);  // flag + floats of one direction
  if (h.unique > rest / per || rest != h.unique * per) throw InputError(corrupt);
  cp.done.resize(h.unique);
  r.raw(cp.done.data(), cp.done.size());
  uint64_t counted = 0;
  for (uint8_t d : cp.done) {
    if (d > 1) throw InputError(corrupt);
    counted += d;
  }
  if (counted != n_done) throw InputError(corrupt);
  cp.values.resize(h.unique * c);
  r.raw(cp.values.data(), 4 * cp.values.size());
  return cp;
}

void check_resumable(const CheckpointHeader& saved, const CheckpointHeader& wanted, const fs::path& path) {
  const std::string where = path.string() + ": cannot resume: ";
  const std::string fix = "; delete the checkpoint to start over, or resume with the original inputs";
  // Most specific first: the model hash also covers the settings, so it is compared after them.
  if (saved.az_step_deg != wanted.az_step_deg || saved.el_step_deg != wanted.el_step_deg ||
      saved.unique != wanted.unique) {
    std::ostringstream s;
    s.precision(17);
    s << where << "the checkpoint is for a different grid (az step " << saved.az_step_deg << " deg, el step "
      << saved.el_step_deg << " deg; asked for " << wanted.az_step_deg << " and " << wanted.el_step_deg << ")"
      << fix;
    throw InputError(s.str());
  }
  if (saved.solver_settings != wanted.solver_settings)
    throw InputError(where + "the solver settings differ (checkpoint " + saved.solver_settings + ", now " +
                     wanted.solver_settings + ")" + fix);
  if (saved.model_hash != wanted.model_hash)
    throw InputError(where + "the checkpoint was made for a different model (model hash " + saved.model_hash +
                     ", this model " + wanted.model_hash + "): the model file or one of its mesh files changed" +
                     fix);
  if (saved.scope != wanted.scope)
    throw InputError(where + "the checkpoint is of another part of the table (" + saved.scope + "; asked for " +
                     wanted.scope + ")" + fix);
  if (saved.channels != wanted.channels)
    throw InputError(where + "the checkpoint has different channels" + fix);
  if (saved.facetray_version != wanted.facetray_version)
    throw InputError(where + "the checkpoint was written by facetray " + saved.facetray_version +
                     " and this is facetray " + wanted.facetray_version + fix);
}

}  // namespace facetray
