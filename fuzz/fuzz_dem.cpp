// libFuzzer target: any bytes handed to the DEM loader (through GDAL's in-memory file system)
// give a grid or an error, never a crash.
#include <cstdint>
#include <string>

#include <gdal.h>
#include <cpl_vsi.h>

#include "mavoid/io/dem.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool registered = [] { GDALAllRegister(); return true; }();
  (void)registered;
  // Alternate the file name so that both the ASCII-grid and the GeoTIFF drivers see input.
  const char* name = (size > 0 && (data[0] & 1)) ? "/vsimem/fuzz.asc" : "/vsimem/fuzz.tif";
  VSILFILE* f = VSIFileFromMemBuffer(name, const_cast<GByte*>(data), static_cast<vsi_l_offset>(size), FALSE);
  if (!f) return 0;
  VSIFCloseL(f);
  const mavoid::io::DemLoadResult r = mavoid::io::load_dem({name}, std::nullopt);
  if (!r.grid && r.error.empty()) __builtin_trap();
  VSIUnlink(name);
  return 0;
}
