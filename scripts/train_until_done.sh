#!/usr/bin/env bash
# Train, and resume after a rollout worker dies (train exits 75, EX_TEMPFAIL, with its last
# update's checkpoint saved), until the run ends. Usage:
#   bash scripts/train_until_done.sh RUN_DIR [train options...]   (starts or resumes RUN_DIR)
set -u
run_dir=$1; shift
python=${PYTHON:-python}
if [ -f "$run_dir/state.json" ]; then
  "$python" -m drake_ferl.train --resume "$run_dir"
else
  "$python" -m drake_ferl.train --run-dir "$run_dir" "$@"
fi
status=$?
while [ "$status" -eq 75 ]; do
  echo "train_until_done: a worker died; resuming $run_dir" >&2
  "$python" -m drake_ferl.train --resume "$run_dir"
  status=$?
done
exit "$status"
