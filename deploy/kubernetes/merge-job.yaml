# The merge step of study-job.yaml: the shard files on the shared volume become the outputs
# the shards' command line names (/work/rows.csv), exactly as the unsharded run writes
# them; a missing, duplicated or foreign shard fails the Job (exit code 2).
apiVersion: batch/v1
kind: Job
metadata:
  name: tiedarch-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: tiedarch:latest
          imagePullPolicy: IfNotPresent
          workingDir: /work
          args: ["merge", "/work/shards"]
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
