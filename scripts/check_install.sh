#!/usr/bin/env bash
# Installs the build to a temporary prefix, then builds and runs both examples against it, as a
# user would: the embedding application and an out-of-tree planner module.
#   bash scripts/check_install.sh BUILD_DIR
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$(cd "${1:?usage: check_install.sh BUILD_DIR}" && pwd)"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
prefix="$work/prefix"

cmake --install "$build" --prefix "$prefix" >/dev/null
for example in embed_in_ompl_app custom_planner_plugin ompl_benchmark; do
  cmake -S "$here/examples/$example" -B "$work/$example" -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$work/$example" -j 2 >/dev/null
done

echo "== embedding: the swarm scenario as an OMPL problem, E2Coop chosen by name"
"$work/embed_in_ompl_app/embed_in_ompl_app" "$here/examples/embed_in_ompl_app/planners.yaml" E2Coop \
  "$prefix/share/e2coop/scenarios/demo_single.yaml"
echo "== embedding: OMPL's 2-D point robot, E2Coop chosen by name"
"$work/embed_in_ompl_app/embed_in_ompl_app" "$here/examples/embed_in_ompl_app/planners.yaml" E2Coop

echo "== an OMPL benchmark program: E2Coop, RRTstar and RRTConnect -> logs -> database -> PDF"
# 1 s per run: E2Coop needs about 20 ms for a problem, RRTstar takes the whole second; a loaded
# machine (the suite runs two tests at a time, one of them Chromium) must not cut E2Coop short.
"$work/ompl_benchmark/ompl_benchmark" "$work/bench" 3 1.0
ompl_benchmark_statistics "$work/bench/disc.log" "$work/bench/wall.log" "$work/bench/closed.log" \
  -d "$work/bench/results.db" >/dev/null
ompl_benchmark_statistics -d "$work/bench/results.db" -p >/dev/null 2>&1
[ -s "$work/bench/results.pdf" ] || { echo "no results.pdf" >&2; exit 1; }
# Per problem: E2Coop's three runs solved exactly, with three different seeds and non-empty planner data.
e2coop_runs="$(sqlite3 -batch "$work/bench/results.db" "SELECT e.name, COUNT(*), COUNT(DISTINCT r.seed),
  MIN(r.graph_states), SUM(r.status = (SELECT value FROM enums WHERE name='status' AND description='Exact solution'))
  FROM runs r JOIN plannerConfigs p ON r.plannerid = p.id JOIN experiments e ON r.experimentid = e.id
  WHERE p.name LIKE '%E2Coop%' AND e.name != 'closed' GROUP BY e.name ORDER BY e.name")"
echo "$e2coop_runs"
while IFS='|' read -r problem count seeds states exact; do
  [ "$count" = 3 ] && [ "$seeds" = 3 ] && [ "$states" -gt 2 ] && [ "$exact" = 3 ] ||
    { echo "E2Coop on $problem: $count runs, $seeds seeds, $states graph states, $exact exact" >&2; exit 1; }
done <<<"$e2coop_runs"
[ "$(wc -l <<<"$e2coop_runs")" = 2 ] || { echo "expected the disc and wall problems" >&2; exit 1; }
# The closed problem: every planner's every run is an approximate solution, E2Coop's as RRTstar's.
closed="$(sqlite3 -batch "$work/bench/results.db" "SELECT p.name, COUNT(*), SUM(r.status =
  (SELECT value FROM enums WHERE name='status' AND description='Approximate solution'))
  FROM runs r JOIN plannerConfigs p ON r.plannerid = p.id JOIN experiments e ON r.experimentid = e.id
  WHERE e.name = 'closed' GROUP BY p.name ORDER BY p.name")"
echo "$closed"
while IFS='|' read -r planner count approximate; do
  [ "$count" = 3 ] && [ "$approximate" = 3 ] ||
    { echo "$planner on the closed problem: $approximate of $count approximate" >&2; exit 1; }
done <<<"$closed"
[ "$(wc -l <<<"$closed")" = 3 ] || { echo "expected three planners on the closed problem" >&2; exit 1; }

echo "== out-of-tree module on E2COOP_PLUGIN_PATH"
export E2COOP_PLUGIN_PATH="$work/custom_planner_plugin"
# The listing is captured before it is searched: with pipefail, `e2coop planners | grep -q` fails
# whenever grep exits at its first match while e2coop is still writing (SIGPIPE).
listing="$("$prefix/bin/e2coop" planners --config "$here/examples/custom_planner_plugin/planners.yaml")"
grep -q "example/Evade" <<<"$listing" || { echo "example/Evade not listed" >&2; exit 1; }
"$prefix/bin/e2coop" run "$prefix/share/e2coop/scenarios/obstacle_in_front.yaml" --planner Evade \
  --config "$here/examples/custom_planner_plugin/planners.yaml"
echo "== the package's paths, at the prefix and in a relocated copy of it"
mkdir -p "$work/paths"
cat >"$work/paths/CMakeLists.txt" <<'EOF'
cmake_minimum_required(VERSION 3.16)
project(e2coop_paths NONE)
find_package(e2coop REQUIRED)
file(WRITE "${CMAKE_BINARY_DIR}/paths.txt"
     "${e2coop_PLUGIN_DIR}\n${e2coop_COMMAND}\n${e2coop_DATA_DIR}\n")
EOF
cp -a "$prefix" "$work/moved"
for root in "$prefix" "$work/moved"; do
  rm -rf "$work/paths/build"
  cmake -S "$work/paths" -B "$work/paths/build" -DCMAKE_PREFIX_PATH="$root" >/dev/null
  { read -r plugin_dir; read -r command; read -r data_dir; } <"$work/paths/build/paths.txt"
  for path in "$plugin_dir" "$command" "$data_dir"; do
    case "$(realpath -m "$path")" in
      "$(realpath "$root")"/*) ;;
      *) echo "find_package(e2coop) from $root gave $path, outside the prefix" >&2; exit 1 ;;
    esac
  done
  [ -f "$plugin_dir/e2coop_planners.e2coop-plugin" ] || { echo "no modules in $plugin_dir" >&2; exit 1; }
  [ -x "$command" ] || { echo "$command is not the command" >&2; exit 1; }
  { [ -f "$data_dir/planners.yaml" ] && [ -d "$data_dir/scenarios" ]; } ||
    { echo "no planners.yaml and scenarios/ in $data_dir" >&2; exit 1; }
  "$command" run "$data_dir/scenarios/demo_single.yaml" --planner E2Coop --json >/dev/null
  if [ "$root" != "$prefix" ]; then  # an OMPL application built against the relocated copy
    rm -rf "$work/moved_bench"
    cmake -S "$here/examples/ompl_benchmark" -B "$work/moved_bench" -DCMAKE_PREFIX_PATH="$root" \
      -DCMAKE_BUILD_TYPE=Release >/dev/null
    cmake --build "$work/moved_bench" -j 2 >/dev/null
    "$work/moved_bench/ompl_benchmark" "$work/moved_bench/out" 1 0.1 >/dev/null
    libraries="$(ldd "$work/moved_bench/ompl_benchmark")"  # captured: see the listing above
    grep -qF "$(realpath "$root")/lib/libe2coop_e2coop_planner" <<<"$libraries" ||
      { echo "the application built against $root does not use its library" >&2; exit 1; }
  fi
  echo "$root: $plugin_dir, $command, $data_dir"
done
echo "== e2coop::ompl is the consumer's OMPL: no OMPL path of the build machine in the package"
if grep -n "ompl-1\|libompl" "$prefix"/lib/cmake/e2coop/e2coopTargets*.cmake; then
  echo "the exported targets name an OMPL path of the build machine" >&2; exit 1
fi
mkdir -p "$work/other_ompl/fake" "$work/other_ompl/app"
cat >"$work/other_ompl/fake/omplConfig.cmake" <<'EOF'
# An OMPL built from source somewhere else, as find_package(ompl) would describe it.
set(OMPL_FOUND TRUE)
set(OMPL_INCLUDE_DIRS /opt/ompl-source/include/ompl-1.5)
set(OMPL_LIBRARIES /opt/ompl-source/lib/libompl.so)
EOF
cat >"$work/other_ompl/app/CMakeLists.txt" <<'EOF'
cmake_minimum_required(VERSION 3.16)
project(e2coop_other_ompl NONE)
find_package(e2coop REQUIRED)
get_target_property(inc e2coop::ompl INTERFACE_INCLUDE_DIRECTORIES)
get_target_property(lib e2coop::ompl INTERFACE_LINK_LIBRARIES)
file(WRITE "${CMAKE_BINARY_DIR}/ompl.txt" "${inc}\n${lib}\n")
EOF
cmake -S "$work/other_ompl/app" -B "$work/other_ompl/build" -DCMAKE_PREFIX_PATH="$prefix" \
  -Dompl_DIR="$work/other_ompl/fake" >/dev/null
{ read -r inc; read -r lib; } <"$work/other_ompl/build/ompl.txt"
case ";$inc;" in *";/opt/ompl-source/include/ompl-1.5;"*) ok=1 ;; *) ok=0 ;; esac
case "$inc" in *"/usr/include/ompl"*) ok=0 ;; esac
[ "$ok" = 1 ] && [ "$lib" = /opt/ompl-source/lib/libompl.so ] ||
  { echo "e2coop::ompl is '$inc' '$lib', not the consumer's OMPL" >&2; exit 1; }
echo "e2coop::ompl: $inc, $lib"
echo "== no path of the source tree in the installed programs and libraries (messages included)"
if grep -rl --binary-files=binary -F "$here/" "$prefix/bin" "$prefix/lib"; then
  echo "the files above carry the source tree's path ($here)" >&2; exit 1
fi
echo "install check: OK"
