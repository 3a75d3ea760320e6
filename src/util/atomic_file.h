#pragma once
// Writing outputs so that a crash, a kill or a full disk never leaves a
// truncated file under a final name (OIIO PR #1797): write to a temporary name
// in the same folder, then rename() it into place, which POSIX makes atomic.

#include <string>

namespace smear {

class AtomicFile {
  public:
    // Creates the final path's folder if needed. Throws std::runtime_error
    // naming the folder when it cannot be created or written.
    explicit AtomicFile(std::string final_path);
    ~AtomicFile();  // removes the temporary file unless Commit() succeeded
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    // Where the writer should write: same folder, hidden, unique per process.
    // The extension is kept so format-sniffing writers (OIIO) pick the format.
    const std::string& temp_path() const { return temp_path_; }
    const std::string& final_path() const { return final_path_; }

    // fsyncs the temporary file and renames it over the final path. Throws
    // std::runtime_error (and removes the temporary) on failure.
    void Commit();

  private:
    std::string final_path_;
    std::string temp_path_;
    bool committed_ = false;
    int slot_ = -1;  // entry in the signal-cleanup table
};

// Installs SIGINT/SIGTERM handlers that remove every uncommitted temporary
// file, then let the signal take its default course (exit status 128+sig).
// A caller that wants a clean stop between frames polls StopRequested()
// instead: with `graceful` the first signal only sets the flag, a second one
// cleans up and exits at once.
void InstallInterruptCleanup(bool graceful);
bool StopRequested();
int StopSignal();  // the signal that asked to stop, 0 if none

}  // namespace smear
