#pragma once
/// @file
/// An append-only file of completed model evaluations, so that a long transformation killed
/// part-way resumes where it stopped instead of starting again.

#include <ampc/fuzzy/status.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace ampc::fuzzy {

namespace detail {

/// FNV-1a, 64 bit: the checksum of the checkpoint's header and records (cheap next to a model
/// evaluation; detects truncation, flipped bits and records moved from another file).
class Fnv1a {
 public:
  /// Starts from @p seed (the offset basis by default).
  explicit Fnv1a(std::uint64_t seed = 0xcbf29ce484222325ULL) noexcept : hash_(seed) {}
  /// Mixes in @p bytes.
  Fnv1a& add(std::span<const std::byte> bytes) noexcept {
    for (const std::byte b : bytes) {
      hash_ ^= static_cast<std::uint64_t>(b);
      hash_ *= 0x100000001b3ULL;
    }
    return *this;
  }
  /// Mixes in the object representation of @p value.
  template <typename T>
  Fnv1a& add_value(const T& value) noexcept {
    return add(std::as_bytes(std::span<const T, 1>(&value, 1)));
  }
  /// The hash so far.
  [[nodiscard]] std::uint64_t value() const noexcept { return hash_; }

 private:
  std::uint64_t hash_;
};

}  // namespace detail

/// A checkpoint file shared by the transformations of one study (e.g. one per controller).
///
/// Layout (native byte order, which the header records): a header — magic `AMPCFZCK`, format
/// version, byte-order tag, the study text, its checksum — then records appended one per
/// completed grid point: section key, point index, payload size, the K output values as stored
/// in memory, and a checksum over the record seeded with the header's. A section key identifies
/// one transformation (its label, Scalar type, form, levels and every grid coordinate), so the
/// records of several transformations share the file without mixing.
///
/// Opening validates the whole file: a file that is not a checkpoint, was written for another
/// study text or by an incompatible build is refused (CheckpointMismatch); a truncated or
/// corrupt record (CheckpointCorrupt) is refused too rather than skipped, so nothing is
/// silently mixed in; error() then names the file, the byte offset and what to do. Records are
/// written with one write and flushed, so a killed process leaves only complete records (a
/// power loss may still cut the last one: it is reported as truncated).
class Checkpoint {
 public:
  /// Record payload of one grid point: its K output values' bytes.
  using Payload = std::vector<std::byte>;

  /// A closed checkpoint (open() it).
  Checkpoint() = default;

  /// Opens @p path for the study described by @p study (any text that changes whenever the
  /// results would: model, options, version), creating it with its header when missing or
  /// empty, else reading and validating every record.
  /// @return Success, CheckpointIoError, CheckpointCorrupt or CheckpointMismatch (see error())
  [[nodiscard]] FuzzyStatus open(const std::filesystem::path& path, std::string_view study) {
    close();
    path_ = path;
    study_ = std::string(study);
    std::error_code ec;
    const bool exists = std::filesystem::exists(path, ec);
    if (ec) return fail(FuzzyStatus::CheckpointIoError, "cannot be accessed: " + ec.message());
    const std::uintmax_t size = exists ? std::filesystem::file_size(path, ec) : 0;
    if (ec) return fail(FuzzyStatus::CheckpointIoError, "cannot be read: " + ec.message());
    if (size == 0) {
      file_.reset(std::fopen(path.c_str(), "wb"));
      if (!file_) return fail(FuzzyStatus::CheckpointIoError, "cannot be created");
      const std::vector<std::byte> header = make_header();
      header_checksum_ = detail::Fnv1a().add(header).value();
      return write_checksummed(header, detail::Fnv1a().add(header));
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) return fail(FuzzyStatus::CheckpointIoError, "cannot be read");
    const std::vector<char> text((std::istreambuf_iterator<char>(in)),
                                 std::istreambuf_iterator<char>());
    if (in.bad()) return fail(FuzzyStatus::CheckpointIoError, "cannot be read");
    const FuzzyStatus read = parse(std::as_bytes(std::span<const char>(text)));
    if (read != FuzzyStatus::Success) return read;
    file_.reset(std::fopen(path.c_str(), "ab"));
    if (!file_) return fail(FuzzyStatus::CheckpointIoError, "cannot be opened for appending");
    return FuzzyStatus::Success;
  }

  /// True after a successful open().
  [[nodiscard]] bool is_open() const noexcept { return file_ != nullptr; }
  /// The file's path.
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  /// What went wrong in the last failed call, naming the file; empty after success.
  [[nodiscard]] const std::string& error() const noexcept { return error_; }
  /// Number of records read at open() plus those appended since.
  [[nodiscard]] std::size_t records() const noexcept { return records_; }

  /// The records of section @p key, point index → payload (empty when there are none).
  [[nodiscard]] const std::map<std::uint64_t, Payload>& section(std::uint64_t key) const {
    static const std::map<std::uint64_t, Payload> none;
    const auto found = sections_.find(key);
    return found == sections_.end() ? none : found->second;
  }

  /// Appends and flushes the record of @p point in section @p key (not thread-safe: the caller
  /// serializes). @return Success or CheckpointIoError (see error())
  [[nodiscard]] FuzzyStatus append(std::uint64_t key, std::uint64_t point,
                                   std::span<const std::byte> payload) {
    if (!file_) return fail(FuzzyStatus::CheckpointIoError, "is not open");
    std::vector<std::byte> record;
    put(record, key);
    put(record, point);
    put(record, static_cast<std::uint64_t>(payload.size()));
    record.insert(record.end(), payload.begin(), payload.end());
    const FuzzyStatus status =
        write_checksummed(record, detail::Fnv1a(header_checksum_).add(record));
    if (status == FuzzyStatus::Success) {
      sections_[key].emplace(point, Payload(payload.begin(), payload.end()));
      ++records_;
    }
    return status;
  }

  /// Marks the file unusable for this run, as open() does for a bad file: for a caller that
  /// finds its records inconsistent with what it expects. @return @p status
  FuzzyStatus refuse(FuzzyStatus status, const std::string& what) { return fail(status, what); }

  /// Closes the file (records already written stay).
  void close() noexcept {
    file_.reset();
    sections_.clear();
    records_ = 0;
  }

 private:
  struct Closer {
    void operator()(std::FILE* f) const noexcept { std::fclose(f); }
  };
  static constexpr char magic_[8] = {'A', 'M', 'P', 'C', 'F', 'Z', 'C', 'K'};
  static constexpr std::uint32_t version_ = 1;
  static constexpr std::uint32_t byte_order_ = 0x01020304;

  template <typename T>
  static void put(std::vector<std::byte>& out, const T& value) {
    const auto bytes = std::as_bytes(std::span<const T, 1>(&value, 1));
    out.insert(out.end(), bytes.begin(), bytes.end());
  }
  // Reads a T at offset, advancing it; false when fewer bytes remain.
  template <typename T>
  static bool get(std::span<const std::byte> in, std::size_t& offset, T& value) noexcept {
    if (in.size() - offset < sizeof(T)) return false;
    std::memcpy(&value, in.data() + offset, sizeof(T));
    offset += sizeof(T);
    return true;
  }

  [[nodiscard]] std::vector<std::byte> make_header() const {
    std::vector<std::byte> header;
    for (const char c : magic_) header.push_back(static_cast<std::byte>(c));
    put(header, version_);
    put(header, byte_order_);
    put(header, static_cast<std::uint64_t>(study_.size()));
    for (const char c : study_) header.push_back(static_cast<std::byte>(c));
    return header;
  }

  FuzzyStatus parse(std::span<const std::byte> in) {
    const std::vector<std::byte> expected = make_header();
    std::size_t offset = 0;
    if (in.size() < sizeof magic_ || std::memcmp(in.data(), magic_, sizeof magic_) != 0) {
      return fail(FuzzyStatus::CheckpointMismatch,
                  "is not an ampc fuzzy checkpoint (use a new file name or delete it)");
    }
    offset = sizeof magic_;
    std::uint32_t version = 0, order = 0;
    std::uint64_t length = 0;
    if (!get(in, offset, version) || !get(in, offset, order) || !get(in, offset, length) ||
        in.size() - offset < length) {
      return fail(FuzzyStatus::CheckpointCorrupt, "has a truncated header (delete it)");
    }
    if (version != version_ || order != byte_order_) {
      return fail(FuzzyStatus::CheckpointMismatch,
                  "was written by an incompatible ampc build (format " + std::to_string(version) +
                      "; delete it)");
    }
    const std::string study(reinterpret_cast<const char*>(in.data() + offset), length);
    offset += length;
    std::uint64_t checksum = 0;
    const std::span<const std::byte> header = in.first(offset);
    if (!get(in, offset, checksum) || checksum != detail::Fnv1a().add(header).value()) {
      return fail(FuzzyStatus::CheckpointCorrupt, "has a corrupt header (delete it)");
    }
    if (study != study_) {
      return fail(FuzzyStatus::CheckpointMismatch, "belongs to another study: written for \"" +
                                                       study + "\", this run is \"" + study_ +
                                                       "\" (use another file)");
    }
    header_checksum_ = checksum;
    while (offset < in.size()) {
      const std::size_t start = offset;
      std::uint64_t key = 0, point = 0, bytes = 0, sum = 0;
      const bool complete = get(in, offset, key) && get(in, offset, point) &&
                            get(in, offset, bytes) && in.size() - offset >= bytes &&
                            (offset += bytes, get(in, offset, sum));
      const std::string keep = " (delete it, or cut it to " + std::to_string(start) +
                               " bytes to keep its " + std::to_string(records_) +
                               " complete records)";
      if (!complete) {
        return fail(FuzzyStatus::CheckpointCorrupt,
                    "has a truncated record at byte " + std::to_string(start) + keep);
      }
      const std::span<const std::byte> record = in.subspan(start, offset - start - sizeof sum);
      if (sum != detail::Fnv1a(header_checksum_).add(record).value()) {
        return fail(FuzzyStatus::CheckpointCorrupt,
                    "has a corrupt record at byte " + std::to_string(start) + keep);
      }
      const std::span<const std::byte> payload = record.last(bytes);
      sections_[key].emplace(point, Payload(payload.begin(), payload.end()));
      ++records_;
    }
    error_.clear();
    return FuzzyStatus::Success;
  }

  FuzzyStatus write_checksummed(const std::vector<std::byte>& data, const detail::Fnv1a& sum) {
    std::vector<std::byte> out = data;
    put(out, sum.value());
    if (std::fwrite(out.data(), 1, out.size(), file_.get()) != out.size() ||
        std::fflush(file_.get()) != 0) {
      return fail(FuzzyStatus::CheckpointIoError, "cannot be written");
    }
    error_.clear();
    return FuzzyStatus::Success;
  }

  FuzzyStatus fail(FuzzyStatus status, const std::string& what) {
    error_ = "checkpoint " + path_.string() + " " + what;
    file_.reset();
    sections_.clear();
    records_ = 0;
    return status;
  }

  std::filesystem::path path_;
  std::string study_;
  std::string error_;
  std::unique_ptr<std::FILE, Closer> file_;
  std::uint64_t header_checksum_ = 0;
  std::map<std::uint64_t, std::map<std::uint64_t, Payload>> sections_;
  std::size_t records_ = 0;
};

}  // namespace ampc::fuzzy
