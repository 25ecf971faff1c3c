// Zip archives in memory, read through libzip with the checks a hostile file needs: every member's
// declared size is checked against what the archive can hold before anything is allocated, members are
// read in steps (a reader may look at a header before committing to the rest) and CRC-checked.
// Shared by the .npz reader and the torch.save (zip) reader.
#pragma once
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <unordered_map>
#include <vector>

namespace imuposer {

struct ZipEntry {
  std::string name;        // as stored; folder entries ("a/") are left out of entries()
  std::uint64_t size = 0;  // declared uncompressed size, already checked
  std::uint64_t index = 0;
};

class ZipReader {
 public:
  // `data` must outlive the reader. `what` names the archive in errors, `kind` what it should be
  // ("not a valid KIND: why"). Throws InputError when `data` is not a zip archive, an entry is unreadable, or a member
  // declares more than it can hold (stored: its bytes; deflated: 1100× them; any: 4 GiB).
  ZipReader(std::span<const std::uint8_t> data, const std::string& what, const std::string& kind = "zip archive");
  ~ZipReader();
  ZipReader(const ZipReader&) = delete;
  ZipReader& operator=(const ZipReader&) = delete;

  const std::vector<ZipEntry>& entries() const { return entries_; }
  // The entry named `name`, or nullptr.
  const ZipEntry* find(const std::string& name) const;

  // One member being read: read_to(buf, n) grows `buf` to the member's first n bytes (n ≤ size),
  // reading on from what `buf` already holds; finish(buf) checks the CRC once buf holds it all.
  class Member {
   public:
    ~Member();
    Member(Member&&) noexcept;
    void read_to(std::vector<std::uint8_t>& buf, std::uint64_t n);
    void finish(const std::vector<std::uint8_t>& buf) const;

   private:
    friend class ZipReader;
    struct State;
    explicit Member(std::unique_ptr<State> s);
    std::unique_ptr<State> s_;
  };
  Member open(const ZipEntry& e) const;
  // The whole member, CRC-checked.
  std::vector<std::uint8_t> read(const ZipEntry& e) const;

 private:
  struct State;
  std::unique_ptr<State> s_;
  std::vector<ZipEntry> entries_;
  std::unordered_map<std::string, std::size_t> by_name_;  // entries_ index (the first of a name)
  std::string what_;
};

// True when `data` starts with a zip local-file header ("PK\3\4").
bool looks_like_zip(std::span<const std::uint8_t> data);

}  // namespace imuposer
