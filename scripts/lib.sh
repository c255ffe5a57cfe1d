# Shared by scripts/main-job and scripts/test-all.

# Debian packages each command needs (none is assumed installed).
MAIN_DEBIAN_PACKAGES=""
# Bindings and packaging tests (each script installs its own; test-all installs them all).
C_TESTS_DEBIAN_PACKAGES="gcc g++ valgrind python3"
PACKAGING_DEBIAN_PACKAGES="gcc make cmake pkg-config binutils"
PYTHON_DEBIAN_PACKAGES="python3 python3-numpy python3-venv"
CSHARP_DEBIAN_PACKAGES="mono-mcs mono-runtime"
CPP_TESTS_DEBIAN_PACKAGES="cmake g++ make libcgal-dev libopenmesh-dev valgrind"
TEST_DEBIAN_PACKAGES="$C_TESTS_DEBIAN_PACKAGES $PACKAGING_DEBIAN_PACKAGES $PYTHON_DEBIAN_PACKAGES $CSHARP_DEBIAN_PACKAGES $CPP_TESTS_DEBIAN_PACKAGES"
# Files the main job must write (checked by the test command).
MAIN_JOB_OUTPUTS="density.png points.svg mesh.svg mesh.obj quads.svg quads.obj toolpath.svg toolpath.csv toolpath.json toolpath.gcode summary.txt"

# Prints a section heading. Under a script that called `section_times_on_exit` (test-all), every
# section, also those of the scripts it runs, is timed into $SECTION_LOG, and the table is printed
# when that script exits, on success or failure (nested scripts' sections indented).
export SECTION_DEPTH=$(( ${SECTION_DEPTH:--1} + 1 ))
SECTION_STARTED=""
SECTION_CURRENT=""
section_close() {
  if [ -n "${SECTION_LOG:-}" ] && [ -n "$SECTION_STARTED" ]; then
    printf '%s\t%s\t%s\n' "$SECTION_DEPTH" "$(( $(date +%s) - SECTION_STARTED ))" "$SECTION_CURRENT" >> "$SECTION_LOG"
  fi
  SECTION_STARTED=""
}
section() {
  section_close
  printf '\n=== %s\n' "$*"
  SECTION_CURRENT="$*"
  SECTION_STARTED="$(date +%s)"
}
print_section_times() {
  local status=$? depth seconds name total=0
  section_close
  printf '\n=== time per section (s; the sections of the scripts a section runs are indented below it)\n'
  # Nested scripts finish their sections before the enclosing one: print each enclosing section
  # before the lines recorded while it ran.
  local pending=()
  while IFS=$'\t' read -r depth seconds name; do
    if [ "$depth" -gt 0 ]; then
      pending+=("$(printf '%6d    %s' "$seconds" "$name")")
    else
      printf '%6d  %s\n' "$seconds" "$name"
      [ ${#pending[@]} -gt 0 ] && printf '%s\n' "${pending[@]}"
      pending=()
      total=$(( total + seconds ))
    fi
  done < "$SECTION_LOG"
  printf '%6d  total\n' "$total"
  return $status
}
# A nested script records its last section when it exits (a script that sets its own EXIT trap
# calls section_close in it).
if [ "$SECTION_DEPTH" -gt 0 ]; then trap section_close EXIT; fi
section_times_on_exit() {
  mkdir -p target
  export SECTION_LOG="$PWD/target/section-times.tsv"
  : > "$SECTION_LOG"
  trap print_section_times EXIT
}

# Installs the named Debian packages that are missing; runs apt-get update once, only if needed.
install_debian_packages() {
  local missing=()
  for p in "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  local sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# The shared library's SONAME is libdecayfab.so.<major>.<minor> (build.rs), so a program linked
# against target/<profile>/libdecayfab.so asks the loader for that name: adds it to the folder
# given, as a symlink to libdecayfab.so (scripts/install installs the real file and links).
link_soname() {
  local dir="$1" version major_minor
  version="$(sed -n 's/^version = "\(.*\)"/\1/p' Cargo.toml | head -n 1)"
  major_minor="${version%.*}"
  ln -sfn libdecayfab.so "$dir/libdecayfab.so.$major_minor"
}
