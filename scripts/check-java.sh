#!/bin/sh
# ENHSP (the default planner) runs on Java 17 or newer; stop early with the fix if it is missing.
fix="install it with 'apt-get install -y openjdk-17-jre-headless' (Debian/Ubuntu) or 'brew install openjdk@17' (macOS)"
if ! command -v java >/dev/null 2>&1; then
  echo "kb-agent: java not found on PATH; the ENHSP planner needs Java 17+: $fix" >&2
  exit 1
fi
major=$(java -version 2>&1 | sed -n 's/.*version "\([0-9]*\)\(\.[0-9]*\)*.*/\1/p' | head -n 1)
if [ -z "$major" ] || [ "$major" = "1" ] || [ "$major" -lt 17 ]; then
  echo "kb-agent: java ${major:-?} found, the ENHSP planner needs Java 17+: $fix" >&2
  exit 1
fi
