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
for example in embed_in_ompl_app custom_planner_plugin; do
  cmake -S "$here/examples/$example" -B "$work/$example" -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$work/$example" -j 2 >/dev/null
done

echo "== embedding: the swarm scenario as an OMPL problem, E2Coop chosen by name"
"$work/embed_in_ompl_app/embed_in_ompl_app" "$here/examples/embed_in_ompl_app/planners.yaml" E2Coop \
  "$prefix/share/e2coop/scenarios/demo_single.yaml"
echo "== embedding: OMPL's 2-D point robot, E2Coop chosen by name"
"$work/embed_in_ompl_app/embed_in_ompl_app" "$here/examples/embed_in_ompl_app/planners.yaml" E2Coop

echo "== out-of-tree module on E2COOP_PLUGIN_PATH"
export E2COOP_PLUGIN_PATH="$work/custom_planner_plugin"
# The listing is captured before it is searched: with pipefail, `e2coop planners | grep -q` fails
# whenever grep exits at its first match while e2coop is still writing (SIGPIPE).
listing="$("$prefix/bin/e2coop" planners --config "$here/examples/custom_planner_plugin/planners.yaml")"
grep -q "example/Evade" <<<"$listing" || { echo "example/Evade not listed" >&2; exit 1; }
"$prefix/bin/e2coop" run "$prefix/share/e2coop/scenarios/obstacle_in_front.yaml" --planner Evade \
  --config "$here/examples/custom_planner_plugin/planners.yaml"
echo "install check: OK"
