#!/usr/bin/env bash
# Prints deploy/nginx.conf.template with its placeholders filled in:
#   render-nginx-conf.sh LISTEN HOST:PORT...
#   render-nginx-conf.sh 8080 bolyai-1:8080 bolyai-2:8080 bolyai-3:8080
# LISTEN is what nginx listens on (PORT or ADDRESS:PORT); each HOST:PORT is one bolyai instance.
set -euo pipefail
if [ $# -lt 2 ]; then
  echo "usage: $0 LISTEN HOST:PORT..." >&2
  exit 2
fi
listen=$1
shift
# Anything else could smuggle directives into the config.
if ! [[ $listen =~ ^([A-Za-z0-9.-]+:)?[0-9]+$ ]]; then
  echo "render-nginx-conf: LISTEN must be PORT or ADDRESS:PORT, got '$listen'" >&2
  exit 2
fi
servers=""
for server in "$@"; do
  if ! [[ $server =~ ^[A-Za-z0-9.-]+:[0-9]+$ ]]; then
    echo "render-nginx-conf: each instance must be HOST:PORT, got '$server'" >&2
    exit 2
  fi
  servers+="        server $server max_fails=1 fail_timeout=10s;"$'\n'
done
template="$(dirname "$0")/nginx.conf.template"
while IFS= read -r line; do
  case "$line" in
    @UPSTREAM_SERVERS@) printf '%s' "$servers" ;;
    *) printf '%s\n' "${line//@LISTEN@/$listen}" ;;
  esac
done <"$template"
