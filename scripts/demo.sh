#!/usr/bin/env bash
# The README's main command: installs what is missing, builds, then runs the main job on
# the bundled default: generate the default synthetic ISR-layout sequence (cached when
# present) and print its summary.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
pdt_setup
out=$PDT_ROOT/out/demo
mkdir -p "$out"
python "$PDT_ROOT/scripts/pdt_generate" demo --split eval --out "$out" --skip-existing
python "$PDT_ROOT/scripts/pdt_contact_sheet" "$out/demo.bag" --out "$out/demo_contact_sheet.png"
echo "contact sheet: $out/demo_contact_sheet.png"
