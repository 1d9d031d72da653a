// An append-only journal of finished work items (index -> one line of text), keyed by a
// fingerprint of the command: rerunning the same command after a kill skips what is done, and
// a journal written by another command is ignored. A line cut short by a kill is dropped.
#pragma once

#include <cstddef>
#include <fstream>
#include <map>
#include <mutex>
#include <string>

namespace ripples::io {

class Journal {
public:
    Journal() = default;
    // Loads what a previous run of the same command finished, rewrites the file cleanly and
    // opens it for appending. An empty path disables journaling. Another command's journal is
    // refused (InputError) unless `discard_foreign`.
    Journal(const std::string& path, const std::string& fingerprint, bool discard_foreign = false);
    const std::map<std::size_t, std::string>& completed() const { return completed_; }
    void append(std::size_t index, const std::string& text);  // thread-safe, flushed
    void remove();                                            // when the run is complete

private:
    std::string path_;
    std::map<std::size_t, std::string> completed_;
    std::ofstream out_;
    std::mutex lock_;
};

std::string fnv1a_hex(const std::string& text);  // stable 64-bit fingerprint, hex

}  // namespace ripples::io
