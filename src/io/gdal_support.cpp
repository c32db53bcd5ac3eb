#include "gdal_support.hpp"

#include <gdal.h>

#include <cmath>
#include <mutex>

#include <fmt/format.h>

namespace mavoid::io::detail {

GdalErrorCapture::GdalErrorCapture() {
  CPLErrorReset();
  CPLPushErrorHandlerEx(&GdalErrorCapture::handle, this);
}

GdalErrorCapture::~GdalErrorCapture() { CPLPopErrorHandler(); }

std::string GdalErrorCapture::suffix() const {
  const std::string& m = last_error_.empty() ? last_warning_ : last_error_;
  return m.empty() ? std::string() : " (GDAL: " + m + ")";
}

std::string GdalErrorCapture::error_suffix() const {
  return last_error_.empty() ? std::string() : " (GDAL: " + last_error_ + ")";
}

void GdalErrorCapture::clear() {
  last_error_.clear();
  last_warning_.clear();
  warnings_.clear();
}

void CPL_STDCALL GdalErrorCapture::handle(CPLErr level, CPLErrorNum /*code*/, const char* message) {
  auto* self = static_cast<GdalErrorCapture*>(CPLGetErrorHandlerUserData());
  if (self == nullptr || message == nullptr) return;
  if (level >= CE_Failure) {
    self->last_error_ = message;
  } else if (level == CE_Warning) {
    self->last_warning_ = message;
    if (self->warnings_.size() < 20) self->warnings_.insert(message);
  }
}

std::string origin_problem(const std::optional<world::GeoOrigin>& origin, const std::string& what) {
  if (!origin || (std::abs(origin->lat_deg) <= 90.0 && std::abs(origin->lon_deg) <= 180.0 &&
                  std::isfinite(origin->alt_m)))
    return {};
  return fmt::format("{}: origin ({}, {}, {}) is not a position (lat_deg in [-90, 90], lon_deg in "
                     "[-180, 180], finite alt_m)",
                     what, origin->lat_deg, origin->lon_deg, origin->alt_m);
}

void register_gdal_once() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

}  // namespace mavoid::io::detail
