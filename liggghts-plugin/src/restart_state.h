// SPDX-License-Identifier: GPL-3.0-or-later
// The state a sorter fix keeps in LIGGGHTS' binary restart files (Fix::write_restart / restart),
// so that a run continued from a checkpoint continues the fix's records instead of starting them
// again. A state is a byte string that starts with its own length and the fix style's name and
// version; a reader refuses a state that is cut short, of another style or version, or holds a
// value that is not finite, naming the style (a damaged restart file), instead of reading past it.
#ifndef LMP_SORTER_RESTART_STATE_H
#define LMP_SORTER_RESTART_STATE_H

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace LAMMPS_NS {

class StateWriter {
 public:
  // The state of fix style `style` in layout `version` (raise it whenever the layout changes).
  StateWriter(const std::string &style, std::int64_t version);

  void put(std::int64_t value);
  void put(double value);
  void put(const std::string &text);
  void put(const std::vector<double> &values);
  // Any container of integers (tags, steps), or of pairs of them.
  template <class Integers>
  void put_integers(const Integers &values) {
    put(static_cast<std::int64_t>(values.size()));
    for (const auto &v : values) put(static_cast<std::int64_t>(v));
  }
  template <class Pairs>
  void put_pairs(const Pairs &pairs) {
    put(static_cast<std::int64_t>(pairs.size()));
    for (const auto &p : pairs) {
      put(static_cast<std::int64_t>(p.first));
      put(static_cast<std::int64_t>(p.second));
    }
  }

  // Rank 0 (the only rank with a restart file): the block LIGGGHTS expects, its size as an int,
  // then the bytes.
  void write(FILE *fp) const;
  const std::vector<char> &bytes() const { return bytes_; }

 private:
  void append(const void *data, std::size_t size);
  std::vector<char> bytes_;  // the first 8 bytes hold the total length, set by write()/bytes()
};

// Thrown for a state that cannot be read; the fix turns it into a LIGGGHTS error.
struct DamagedState {
  std::string what;
};

class StateReader {
 public:
  // Checks the length, style and version at the head of `buffer`; throws DamagedState.
  StateReader(const char *buffer, const std::string &style, std::int64_t version);

  std::int64_t integer();
  double real();  // finite
  std::string text();
  std::vector<double> reals();        // finite
  std::vector<double> sparse_reals();  // finite or NaN, which records use for an event that did not happen
  template <class Integers>
  Integers integers() {
    Integers values;
    for (std::int64_t n = count(); n > 0; --n) values.insert(values.end(), static_cast<typename Integers::value_type>(integer()));
    return values;
  }
  template <class Pairs>
  Pairs pairs() {
    Pairs values;
    for (std::int64_t n = count(); n > 0; --n) {
      const auto first = integer();
      const auto second = integer();
      values.insert(values.end(), {static_cast<typename Pairs::value_type::first_type>(first),
                                   static_cast<typename Pairs::value_type::second_type>(second)});
    }
    return values;
  }
  // Throws DamagedState unless every byte was read.
  void finish() const;

 private:
  std::int64_t count();  // a container's size: at most what the rest of the state can hold
  void take(void *data, std::size_t size, const char *what);
  const char *buffer_;
  std::size_t length_ = 0, at_ = 0;
  std::string style_;
};

class LAMMPS;

[[noreturn]] void fail_damaged_state(LAMMPS *lmp, const std::string &style, const DamagedState &damage);

// For Fix::restart() (every rank, with the same buffer): reads the state with `read(reader)`; a
// damaged one stops the run on every rank with the fix style and the reason.
template <class Read>
void read_state(LAMMPS *lmp, const char *buffer, const std::string &style, std::int64_t version, Read &&read) {
  try {
    StateReader reader(buffer, style, version);
    read(reader);
    reader.finish();
  } catch (const DamagedState &damage) {
    fail_damaged_state(lmp, style, damage);
  }
}

// A state is continued only by the fix that writes the same record (`ours`, a file or a
// directory): a restart file of another run (a fork, read by every run that shares it) starts the
// records anew. Returns whether it continues; if not, says so in the screen and log (rank 0).
bool continues_record(LAMMPS *lmp, const std::string &style, const char *id, const std::string &theirs,
                      const std::string &ours);

}  // namespace LAMMPS_NS

#endif
