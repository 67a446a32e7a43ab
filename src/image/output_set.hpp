#pragma once
// OutputSet: the files one command reads and writes, checked before any work, and its outputs
// committed together — all of them or none.
//
// 1. Declare: input() for every file or folder the command reads, output() for every file it
//    will write (a writer's companion files too: an OBJ's .mtl, a texture), live_output() and
//    output_folder() for what a recording writes in place while it runs. A declaration throws
//    videt::Error, one line naming the option and the file, for an output that is the same file
//    as a declared input or another output (by device and inode where the file exists, by
//    canonical folder and name where it does not: `x`, `./x`, `d/../x` and a symlink to x are one
//    file), that exists and is not a regular file (a device such as /dev/full, a FIFO, a folder),
//    or (output() only) whose folder does not exist and is not a declared output_folder() (the
//    command creates it before it stages). Declaring writes nothing.
// 2. Write each output() to stage(path): the same name in a staging folder `.videt-PID-N.part`
//    beside it, so that what a writer puts beside its file lands there too, under its final name.
// 3. commit() renames every staged file into place, in the order declared, and removes the
//    staging folders. Destroyed without commit() (an exception), the set removes everything it
//    staged; the files that were there before are untouched.
// From the first stage() to the end, SIGINT and SIGTERM that would end the process (their
// default action) are held: the staged files are removed, none is committed, and the signal is
// delivered then. A command that handles those signals itself (a stop flag) is not affected.
// One thread declares, stages and commits; the writers may be anywhere in that thread's calls.
#include <sys/types.h>

#include <string>
#include <vector>

namespace videt {

class OutputSet {
public:
    OutputSet() = default;
    ~OutputSet();
    OutputSet(const OutputSet&) = delete;
    OutputSet& operator=(const OutputSet&) = delete;

    // `option` names the file for the user: "-o", "--trace", "LEFT".
    void input(const std::string& path, const std::string& option);  // absent: not checked (the reader will say)
    void output(const std::string& path, const std::string& option);
    // A file written in place while the command runs (not staged): checked as output(), except
    // that its folder may not exist yet.
    void live_output(const std::string& path, const std::string& option);
    // A folder the command creates or fills: absent, or a folder that is not a declared input.
    void output_folder(const std::string& path, const std::string& option);

    // Where to write the declared output `path` (exactly as declared); creates its staging
    // folder on first use. Throws videt::Error naming the option when the folder is not writable.
    std::string stage(const std::string& path);
    // Renames every staged file into place. Throws videt::Error, having renamed nothing, when a
    // target has become something other than a regular file or a file not declared was staged;
    // a rename that still fails (the folder changed meanwhile) leaves the ones before it done.
    void commit();

private:
    struct File {
        std::string path, option;
        std::string folder, name;  // canonical folder, file name: together the key of a file that does not exist
        bool exists = false;
        bool staged = false;  // an output(), written through stage()
        bool folder_kind = false;  // an output_folder()
        dev_t device = 0;
        ino_t inode = 0;
    };
    File resolve(const std::string& path, const std::string& option, bool need_folder) const;
    void add_file(const std::string& path, const std::string& option, bool staged);
    void add_output(File f);  // checks it against every file declared before, then keeps it
    bool is_output_folder(const std::string& folder) const;  // declared by output_folder()
    int staging_of(const File& f) const;  // the staging folder in f's folder, -1: none yet
    void discard() noexcept;  // removes what was staged, delivers a held signal

    std::vector<File> inputs_, outputs_;  // outputs_: staged and live, and output folders
    std::vector<std::string> staging_, staging_folder_;  // each staging folder, the folder it is in
    unsigned holding_ = 0;  // the signals this set holds (bit i: kHeldSignals[i])
};

}  // namespace videt
