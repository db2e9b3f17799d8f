# A tiedarch study as a Kubernetes Indexed Job: `completions` pods, each one shard (its
# JOB_COMPLETION_INDEX, with the count in TIEDARCH_SHARDS: keep the two equal), writing its
# shard file to the shared volume; the merge (merge-job.yaml) runs when the Job is
# complete. The study file comes from the ConfigMap `tiedarch-study`:
#   kubectl create configmap tiedarch-study --from-file=study.toml
# deploy/kubernetes/submit.sh applies both and waits.
apiVersion: batch/v1
kind: Job
metadata:
  name: tiedarch-study
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimitPerIndex: 1
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: shard
          image: tiedarch:latest
          imagePullPolicy: IfNotPresent
          workingDir: /work
          args: ["sweep", "--study", "/study/study.toml", "--csv", "/work/rows.csv",
                 "--shard", "env", "--shard-dir", "/work/shards"]
          env:
            - name: TIEDARCH_SHARDS
              value: "4"
          resources:
            requests:
              cpu: "1"
              memory: 1Gi
          volumeMounts:
            - { name: work, mountPath: /work }
            - { name: study, mountPath: /study }
      volumes:
        - name: work
          persistentVolumeClaim:
            claimName: tiedarch-work
        - name: study
          configMap:
            name: tiedarch-study
---
# The shared folder of the shards and the merged outputs (every pod mounts it).
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: tiedarch-work
spec:
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 1Gi
