#pragma once
// Private to the io layer: what the GDAL readers share.
#include <cpl_error.h>

#include <optional>
#include <set>
#include <string>

#include "mavoid/world/world.hpp"

namespace mavoid::io::detail {

// Collects GDAL's messages while alive instead of letting its default handler print them.
// The handler stack is per thread (cpl_error.cpp), so concurrent loads do not mix messages.
class GdalErrorCapture {
 public:
  GdalErrorCapture();
  ~GdalErrorCapture();
  GdalErrorCapture(const GdalErrorCapture&) = delete;
  GdalErrorCapture& operator=(const GdalErrorCapture&) = delete;

  // The last failure message, or else the last warning, as " (GDAL: ...)"; empty if none.
  [[nodiscard]] std::string suffix() const;
  // The last failure message only, as " (GDAL: ...)".
  [[nodiscard]] std::string error_suffix() const;
  // Distinct warnings, at most 20.
  [[nodiscard]] const std::set<std::string>& warnings() const { return warnings_; }
  void clear();

 private:
  static void CPL_STDCALL handle(CPLErr level, CPLErrorNum code, const char* message);
  std::string last_error_;
  std::string last_warning_;
  std::set<std::string> warnings_;
};

// GDALAllRegister(), once per process.
void register_gdal_once();

// Why an origin cannot tie a file to the globe, prefixed by `what` (a file name), or empty.
std::string origin_problem(const std::optional<world::GeoOrigin>& origin, const std::string& what);

}  // namespace mavoid::io::detail
