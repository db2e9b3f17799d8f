#!/usr/bin/env bash
# Runs a study on Kubernetes: the Indexed Job of the shards, then, once it is complete, the
# merge Job; prints the merge's log. Needs the image (deploy/Dockerfile) where the cluster
# can pull it and the study as a ConfigMap:
#   kubectl create configmap tiedarch-study --from-file=study.toml
#   deploy/kubernetes/submit.sh
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
timeout="${TIEDARCH_TIMEOUT:-24h}"
kubectl apply -f "$here/study-job.yaml"
kubectl wait --for=condition=complete --timeout="$timeout" job/tiedarch-study
kubectl apply -f "$here/merge-job.yaml"
kubectl wait --for=condition=complete --timeout=1h job/tiedarch-merge
kubectl logs job/tiedarch-merge
