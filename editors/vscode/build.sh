#!/usr/bin/env bash
# Builds the VS Code extension: installs its npm dependencies, tests the
# TextMate grammar on the shipped .fab files, and packages faber-VERSION.vsix
# here with vsce. Without npm (or node 20, or the npm registry) it says so
# and exits 0: there is nothing to build.
# Runs from any directory. `--no-package` stops after the grammar test.
set -euo pipefail
cd "$(dirname "$0")"

if ! command -v npm >/dev/null 2>&1 || ! command -v node >/dev/null 2>&1; then
    echo "editors/vscode: npm or node not found: the VS Code extension (.vsix) was not built. Install Node.js 20 or newer (with npm) to build it."
    exit 0
fi
major=$(node -p 'process.versions.node.split(".")[0]')
if [ "$major" -lt 20 ]; then
    echo "editors/vscode: node $(node --version) is older than 20 (what @vscode/vsce needs): the .vsix was not built."
    exit 0
fi

if ! timeout 60 npm ping --silent >/dev/null 2>&1; then
    echo "editors/vscode: the npm registry ($(npm config get registry)) is not reachable: the .vsix was not built."
    exit 0
fi
echo "editors/vscode: npm ci (node $(node --version), npm $(npm --version))"
npm ci --no-audit --no-fund --loglevel=error

node --check extension.js
echo "editors/vscode: grammar test"
npm test --silent

if [ "${1:-}" = "--no-package" ]; then
    exit 0
fi

version=$(node -p 'require("./package.json").version')
out="faber-${version}.vsix"
echo "editors/vscode: packaging ${out}"
# The licence is the workspace's (MIT OR Apache-2.0, in package.json); the
# extension is not published, so it names no repository.
npx --no-install vsce package --skip-license --allow-missing-repository --out "${out}"
ls -l "${out}"
