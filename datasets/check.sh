#!/usr/bin/env bash
# Verifies the shared data sets against datasets.sha256. Usage: datasets/check.sh [DATASETS_DIR]
set -u
here=$(cd "$(dirname "$0")" && pwd)
dir=${1:-$here/../../shared/datasets}
if [ ! -d "$dir" ]; then
  echo "datasets: $dir is absent; nothing to check"
  exit 0
fi
cd "$dir" && sha256sum --quiet -c "$here/datasets.sha256" && echo "datasets: all $(wc -l < "$here/datasets.sha256") files match"
