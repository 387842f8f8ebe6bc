#!/usr/bin/env bash
# Planar models before and after the spatial generator (issue 24): the generated crate and the
# runtime of the commit before the spatial work (28b13fa^) against this checkout's, linked into
# one harness (benches/planar_ab/harness.rs). It compares every array of every planar model in
# both at 1000 random states (fails above 1e-12 relative) and times forward_dynamics in
# alternating rounds. Usage: benches/planar_ab.sh [--once] [MODEL...] (PLANAR_AB_BASE: another
# base commit)
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
base_commit=$(git -C "$root" rev-parse "${PLANAR_AB_BASE:-28b13fa^}")
work=$root/target/planar-ab
base=$work/base
harness=$work/harness

# The base commit's tree, its three crates renamed so that both versions can be linked.
if [ ! -e "$base/.git" ]; then
    git -C "$root" worktree add --detach "$base" "$base_commit"
fi
git -C "$base" checkout --quiet --force --detach "$base_commit" # also undoes the last renames
sed -i -E 's/^name = "occupant-(generated|runtime|realtime)"/name = "occupant-\1-base"/' \
    "$base"/generated/Cargo.toml "$base"/runtime/Cargo.toml "$base"/runtime/realtime/Cargo.toml
sed -i -E 's/^occupant-(generated|realtime) = \{ /occupant-\1 = { package = "occupant-\1-base", /' \
    "$base"/runtime/Cargo.toml "$base"/runtime/realtime/Cargo.toml

# The harness crate: both versions, each model crate in one codegen unit (the setting the base
# shipped; the workspace now builds the generated crate in 16, README "Performance"), so that
# the two sides are compiled alike.
mkdir -p "$harness"
[ -e "$harness/Cargo.lock" ] || cp "$root/Cargo.lock" "$harness/" # the workspace's versions
{
    cat <<EOF
[package]
name = "planar-ab"
version = "0.0.0"
edition = "2021"
publish = false

[[bin]]
name = "planar-ab"
path = "$root/benches/planar_ab/harness.rs"

[dependencies]
old_generated = { package = "occupant-generated-base", path = "$base/generated" }
old_runtime = { package = "occupant-runtime-base", path = "$base/runtime" }
new_generated = { package = "occupant-generated", path = "$root/generated" }
new_runtime = { package = "occupant-runtime", path = "$root/runtime" }
libc = "0.2"

[workspace]
EOF
    for crate in generated runtime realtime; do
        for suffix in "" "-base"; do
            printf '\n[profile.release.package.occupant-%s%s]\ncodegen-units = 1\n' "$crate" "$suffix"
        done
    done
} >"$harness/Cargo.toml"

echo "old: $base_commit; new: $(git -C "$root" rev-parse HEAD)$(git -C "$root" diff --quiet HEAD -- generated runtime || echo ' (modified)')"
echo "machine: $(nproc) cores, $(lscpu | sed -n 's/^Model name: *//p'), load $(cut -d' ' -f1-3 /proc/loadavg)"
cargo run --release --quiet --manifest-path "$harness/Cargo.toml" \
    --target-dir "${CARGO_TARGET_DIR:-$root/target}" -- "$@"
