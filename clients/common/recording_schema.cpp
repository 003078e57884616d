#include "clients/common/recording_schema.hpp"

#include <stdexcept>

#include "clients/common/sqlite_db.hpp"

namespace myofem::clients {

int require_readable_recording(Database& db, const std::string& path) {
  const std::string no_version = path + ": not a myofem recording (no meta.schema_version)";
  std::string version;
  try {
    Statement v(db, "SELECT value FROM meta WHERE key = 'schema_version'");
    if (!v.next()) throw std::runtime_error(no_version);
    version = v.text(0);
  } catch (const std::runtime_error&) {
    throw std::runtime_error(no_version);  // no meta table: another program's database
  }
  for (int k = kOldestReadableSchemaVersion; k <= kRecordingSchemaVersion; ++k)
    if (version == std::to_string(k)) return k;
  throw std::runtime_error(path + ": schema version " + version + ", this program reads " +
                           std::to_string(kOldestReadableSchemaVersion) + " to " +
                           std::to_string(kRecordingSchemaVersion));
}

}  // namespace myofem::clients
