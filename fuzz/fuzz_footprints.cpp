// libFuzzer target: footprint import of arbitrary GeoJSON-ish bytes never crashes.
#include <cstdint>
#include <string>

#include <gdal.h>
#include <cpl_vsi.h>

#include "mavoid/io/footprints.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool registered = [] { GDALAllRegister(); return true; }();
  (void)registered;
  const char* name = "/vsimem/fuzz.geojson";
  VSILFILE* f = VSIFileFromMemBuffer(name, const_cast<GByte*>(data), static_cast<vsi_l_offset>(size), FALSE);
  if (!f) return 0;
  VSIFCloseL(f);
  const mavoid::io::FootprintLoadResult r =
      mavoid::io::load_footprints(name, mavoid::world::GeoOrigin{40.0, -111.0, 0.0}, nullptr);
  (void)r;
  VSIUnlink(name);
  return 0;
}
