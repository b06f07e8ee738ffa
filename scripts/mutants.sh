#!/usr/bin/env bash
# Mutation testing of leg-dynamics and leg-sim with cargo-mutants: every small wrong formula
# (an operator swapped, a comparison moved, a sign dropped) that the tests let pass.
#
#   scripts/mutants.sh                      every mutant of both crates (hours on two cores)
#   scripts/mutants.sh --in-diff BASE       only the lines changed since the revision BASE
#   scripts/mutants.sh --crate leg-sim ...  one crate only (leg-dynamics or leg-sim)
#   scripts/mutants.sh --in-diff HEAD~1 --max 40   skip (exit 0) a crate with more mutants
#
#   scripts/mutants.sh --first "kinematics statics" -- --file F   two passes (below)
#
# Anything after `--` goes to cargo-mutants (e.g. `-- --file crates/leg-dynamics/src/leg.rs`).
# `--first "T ..."` makes a long run quicker: a first pass builds and runs only the crate's
# unit tests and its integration tests T, a second (`--iterate`) runs every test on what the
# first let pass (if it let nothing pass, there is no second; if its baseline failed, the
# script stops with its status). A mutant counts as missed only if the whole suite lets it
# pass.
# leg-dynamics' mutants run its own tests and the Pinocchio comparison (quadleg-tests);
# leg-sim's run leg-sim's. Equivalent mutants are excluded in .cargo/mutants.toml, each with
# its reason. Results go to target/mutants/<crate>/mutants.out; the score printed is caught
# over the mutants that built (caught + missed + timeouts). Exits non-zero if any was missed
# or timed out. MUTANTS_JOBS (default 1) and MUTANTS_TIMEOUT (s; default 120 for leg-dynamics,
# 600 for leg-sim) tune the run. Mutants build with the `mutants` profile of Cargo.toml
# (the test profile at opt-level 1): a build takes longer than in debug, the tests a tenth.
set -euo pipefail
cd "$(dirname "$0")/.."

version=27.1.0
crates=(leg-dynamics leg-sim)
base=""
max=""
first=""
extra=()
while [ $# -gt 0 ]; do
    case "$1" in
        --in-diff) base="$2"; shift 2 ;;
        --crate) crates=("$2"); shift 2 ;;
        --max) max="$2"; shift 2 ;;
        --first) first="$2"; shift 2 ;;
        --) shift; extra=("$@"); break ;;
        *) echo "usage: $0 [--in-diff BASE] [--crate leg-dynamics|leg-sim] [--max N] [--first 'TEST ...'] [-- cargo-mutants args]" >&2; exit 64 ;;
    esac
done

out="target/mutants"
mkdir -p "$out"
diff_args=()
if [ -n "$base" ]; then
    diff_file="$out/changes.diff"
    git diff "$base" -- crates > "$diff_file"
    if [ ! -s "$diff_file" ]; then
        echo "no change to crates/ since $base: nothing to mutate"
        exit 0
    fi
    diff_args=(--in-diff "$diff_file")
fi

if ! cargo mutants --version 2>/dev/null | grep -qF "$version"; then
    cargo install --locked "cargo-mutants@$version"
fi

status=0
summary=()
for crate in "${crates[@]}"; do
    case "$crate" in
        leg-dynamics) tests=(--test-package leg-dynamics --test-package quadleg-tests); timeout=120 ;;
        leg-sim) tests=(--test-package leg-sim); timeout=600 ;;
        *) echo "unknown crate $crate" >&2; exit 64 ;;
    esac
    if [ -n "$max" ] || [ -n "$base" ]; then
        listed=$(cargo mutants --list --package "$crate" ${diff_args[@]+"${diff_args[@]}"} \
            ${extra[@]+"${extra[@]}"} 2>/dev/null | grep -c . || true)
        if [ "$listed" -eq 0 ]; then
            summary+=("$crate: no mutants in the changed lines")
            continue
        fi
        if [ -n "$max" ] && [ "$listed" -gt "$max" ]; then
            summary+=("$crate: $listed mutants, more than --max $max: not run here (run this script by hand)")
            continue
        fi
    fi
    # --iterate re-tests only what the previous run in this folder did not catch.
    case " ${extra[*]-} " in *" --iterate "*) ;; *) rm -rf "$out/$crate" "$out/$crate-first" ;; esac
    start=$(date +%s)
    mutants() {
        cargo mutants --package "$crate" --profile mutants --jobs "${MUTANTS_JOBS:-1}" \
            --timeout "${MUTANTS_TIMEOUT:-$timeout}" --output "$out/$crate" \
            ${diff_args[@]+"${diff_args[@]}"} ${extra[@]+"${extra[@]}"} "$@"
    }
    count() { if [ -f "$out/$1/mutants.out/$2.txt" ]; then grep -c . "$out/$1/mutants.out/$2.txt" || true; else echo 0; fi; }
    first_caught=0 first_unviable=0 iterate=()
    if [ -n "$first" ]; then
        targets=(-C --lib)
        for t in $first; do targets+=(-C --test -C "$t"); done
        first_status=0
        mutants --test-package "$crate" "${targets[@]}" || first_status=$?
        # 2 and 3 (missed, timeouts) are for the second pass to settle; anything else (a
        # failed baseline, 4) ends here.
        case "$first_status" in 0 | 2 | 3) ;; *) exit "$first_status" ;; esac
        rm -rf "$out/$crate-first" && cp -r "$out/$crate" "$out/$crate-first"
        first_caught=$(count "$crate-first" caught) first_unviable=$(count "$crate-first" unviable)
        iterate=(--iterate)
    fi
    caught=$first_caught missed=0 timeouts=0 unviable=$first_unviable
    # With nothing let through, a second pass would test nothing and leave the first pass's
    # lists in its folder, to be counted twice.
    if [ -z "$first" ] || [ $(($(count "$crate-first" missed) + $(count "$crate-first" timeout))) -gt 0 ]; then
        mutants "${tests[@]}" ${iterate[@]+"${iterate[@]}"} || status=$?
        caught=$((caught + $(count "$crate" caught))) missed=$(count "$crate" missed)
        timeouts=$(count "$crate" timeout) unviable=$((unviable + $(count "$crate" unviable)))
    fi
    built=$((caught + missed + timeouts))
    score=$(awk -v c="$caught" -v b="$built" 'BEGIN { if (b > 0) printf "%.1f %%", 100 * c / b; else print "n/a" }')
    summary+=("$crate: $score caught ($caught caught, $missed missed, $timeouts timeouts, $unviable unviable) in $(($(date +%s) - start)) s")
    if [ "$missed" -gt 0 ]; then
        summary+=("  missed:" "$(sed 's/^/    /' "$out/$crate/mutants.out/missed.txt")")
    fi
done

echo
echo "mutation score (caught / built):"
printf '%s\n' "${summary[@]}"
# cargo-mutants exits 0 (all caught), 2 (missed), 3 (timeouts) or 4 (baseline failed).
exit "$status"
