#!/usr/bin/env bash
# Quality harness (docs/quality.md): scripts/quality.py with the Python that has h5py.
exec /usr/bin/python3 "$(dirname "$0")/quality.py" "$@"
