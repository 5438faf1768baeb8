#include "workbench/output_dir.h"

#include <filesystem>
#include <fstream>

namespace cs {

namespace fs = std::filesystem;

Status prepare_output_dir(const std::string& dir, const std::string& flag, bool force) {
    std::error_code ec;
    if (fs::exists(dir, ec)) {
        if (!fs::is_directory(dir, ec)) return make_error(flag + " " + dir + ": exists and is not a directory");
        const bool ours = fs::exists(fs::path(dir) / kOutputMarker, ec);
        const bool empty = fs::is_empty(dir, ec);
        if (!ours && !empty && !force)
            return make_error(flag + " " + dir + ": directory holds files ConeScope did not write; choose another " +
                              flag + " or pass --force to write into it anyway");
    } else {
        fs::create_directories(dir, ec);
        if (ec) return make_error(flag + " " + dir + ": cannot create directory (" + ec.message() + ")");
    }
    std::ofstream marker(fs::path(dir) / kOutputMarker);
    marker << "Written by conescope; it may overwrite the files it wrote here.\n";
    if (!marker) return make_error(flag + " " + dir + ": directory is not writable");
    return ok_status();
}

}  // namespace cs
