#!/usr/bin/env bash
# Fetches the real data sets the io tests read (docs/architecture.md, "Real data that no one
# on the team wrote") into test-data/ (gitignored), or into $MAVOID_TEST_DATA when set:
#   elevation1.tif, elevation2.tif  San Francisco, 1 arc-second, two adjacent GeoTIFF tiles
#   planet_10.068,48.135_10.071,48.137.osm   OpenStreetMap extract with buildings
#     (all three from the Debian package python-osmnx-doc, MIT)
#   volcano.asc   R's volcano (Maunga Whau), 10 m posts, from data/volcano.json of the npm
#     package vega-datasets (BSD-3), converted to an ESRI ASCII grid in local metres
#   luxembourg-elev.tif   Luxembourg, 30 arc-second posts (coarse, non-square cells, nodata
#     round the country), ex/elev.tif of the Debian package r-cran-terra (GPL-3)
#   luxembourg-elev-utm32.tif   the same in UTM zone 32 (EPSG:32632), made here with gdalwarp
# Does nothing when every file is already there. Needs apt-get (Debian), npm, python3 and
# gdalwarp (gdal-bin).
set -euo pipefail

VEGA_DATASETS_VERSION=2.11.0  # has data/volcano.json ({width: 87, height: 61, values})
OSM_FILE='planet_10.068,48.135_10.071,48.137.osm'

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dest="${MAVOID_TEST_DATA:-$root/test-data}"
wanted=(elevation1.tif elevation2.tif "$OSM_FILE" volcano.asc luxembourg-elev.tif luxembourg-elev-utm32.tif)

die() { echo "fetch-test-data: $*" >&2; exit 1; }

all_present() {
  local f
  for f in "${wanted[@]}"; do [[ -s "$dest/$f" ]] || return 1; done
}

summary() {
  echo "fetch-test-data: $1 $dest: ${wanted[*]}"
}

if all_present; then
  summary "already present in"
  exit 0
fi

mkdir -p "$dest"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# apt-get download drops to the _apt user, which must be able to write here.
chmod 755 "$tmp"

# Unpacks Debian package $1 into $tmp/$1 (downloaded, not installed).
unpack_deb() {
  local pkg="$1" deb
  command -v apt-get >/dev/null || die "apt-get not found (a Debian system is needed for $pkg)"
  if ! (cd "$tmp" && apt-get download "$pkg" >"$tmp/apt.log" 2>&1); then
    # A fresh machine may have no package lists yet.
    apt-get update >>"$tmp/apt.log" 2>&1 || true
    (cd "$tmp" && apt-get download "$pkg" >>"$tmp/apt.log" 2>&1) ||
      { cat "$tmp/apt.log" >&2; die "apt-get download $pkg failed"; }
  fi
  deb="$(ls "$tmp"/"$pkg"_*.deb 2>/dev/null | head -n 1)"
  [[ -n "$deb" ]] || die "apt-get download $pkg produced no .deb"
  dpkg -x "$deb" "$tmp/$pkg" || die "dpkg -x $deb failed"
}

# Copies the file named $2 from unpacked package $1 to $dest/$3.
take_from() {
  local found
  found="$(find "$tmp/$1" -type f -path "*$2" | head -n 1)"
  [[ -n "$found" ]] || die "$2 not found inside package $1"
  cp "$found" "$dest/$3"
}

need_osmnx=0
for f in elevation1.tif elevation2.tif "$OSM_FILE"; do [[ -s "$dest/$f" ]] || need_osmnx=1; done
if (( need_osmnx )); then
  unpack_deb python-osmnx-doc
  for f in elevation1.tif elevation2.tif "$OSM_FILE"; do take_from python-osmnx-doc "/$f" "$f"; done
fi

if [[ ! -s "$dest/luxembourg-elev.tif" ]]; then
  unpack_deb r-cran-terra
  take_from r-cran-terra /terra/ex/elev.tif luxembourg-elev.tif
fi
if [[ ! -s "$dest/luxembourg-elev-utm32.tif" ]]; then
  command -v gdalwarp >/dev/null || die "gdalwarp not found (package gdal-bin)"
  gdalwarp -q -overwrite -t_srs EPSG:32632 "$dest/luxembourg-elev.tif" "$dest/luxembourg-elev-utm32.tif.part.tif" ||
    die "gdalwarp to UTM zone 32 failed"
  mv "$dest/luxembourg-elev-utm32.tif.part.tif" "$dest/luxembourg-elev-utm32.tif"
fi

if [[ ! -s "$dest/volcano.asc" ]]; then
  command -v npm >/dev/null || die "npm not found (needed for vega-datasets)"
  command -v python3 >/dev/null || die "python3 not found (needed to convert volcano.json)"
  tarball="$(cd "$tmp" && npm pack --silent "vega-datasets@$VEGA_DATASETS_VERSION" 2>"$tmp/npm.log" | tail -n 1)" ||
    { cat "$tmp/npm.log" >&2; die "npm pack vega-datasets@$VEGA_DATASETS_VERSION failed"; }
  [[ -n "$tarball" && -s "$tmp/$tarball" ]] ||
    { cat "$tmp/npm.log" >&2; die "npm pack vega-datasets@$VEGA_DATASETS_VERSION produced no tarball"; }
  tar -xzf "$tmp/$tarball" -C "$tmp" package/data/volcano.json ||
    die "data/volcano.json not in vega-datasets@$VEGA_DATASETS_VERSION"
  # Row 0 of the JSON is the northern-most row, as in an ASCII grid; posts 10 m apart with the
  # grid's south-west corner at local (0, 0).
  python3 - "$tmp/package/data/volcano.json" "$dest/volcano.asc.part" <<'EOF' ||
import json, sys
with open(sys.argv[1]) as f:
    d = json.load(f)
w, h, v = d["width"], d["height"], d["values"]
if len(v) != w * h:
    sys.exit(f"volcano.json: {len(v)} values, expected width*height = {w * h}")
with open(sys.argv[2], "w") as out:
    out.write(f"ncols {w}\nnrows {h}\nxllcorner 0\nyllcorner 0\ncellsize 10\n")
    for r in range(h):
        out.write(" ".join(str(x) for x in v[r * w:(r + 1) * w]) + "\n")
EOF
    die "converting volcano.json to volcano.asc failed"
  mv "$dest/volcano.asc.part" "$dest/volcano.asc"
fi

all_present || die "some files are still missing in $dest"
summary "fetched into"
