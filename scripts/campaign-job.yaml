# A campaign as a Kubernetes Indexed Job of 4 shards, then a merge Job.
#
#   kubectl apply -f scripts/campaign-job.yaml                     # the shards
#   kubectl wait --for=condition=complete --timeout=24h job/rayproof-campaign
#   kubectl apply -f scripts/campaign-merge-job.yaml               # the merge
#
# Kubernetes runs one pod per completion index 0..completions-1 and gives
# each its index as JOB_COMPLETION_INDEX, but not the count: the count is
# RAYPROOF_SHARD_COUNT, which must equal `completions` (rayproof refuses an
# index not below it). `rayproof campaign --shard auto` reads both; each
# shard writes /out/shard-INDEX on a volume every pod mounts (a
# ReadWriteMany claim), and the merge Job reads them there. A failed pod is
# retried with the same index (backoffLimitPerIndex, Kubernetes 1.29 or
# later; use backoffLimit before), so a shard is never
# run under another number; a shard whose exact cross-checks fail exits 1,
# the Job fails, and the merge is not run.
#
# The image is yours to build: any image with the rayproof binary on PATH
# (`cargo build --release`, then copy target/release/rayproof in).
apiVersion: batch/v1
kind: Job
metadata:
  name: rayproof-campaign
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
          image: rayproof:latest
          env:
            - name: RAYPROOF_SHARD_COUNT
              value: "4" # = completions
          command: ["sh", "-c"]
          args:
            - >-
              exec rayproof campaign --shard auto --cases 100000 --seed 1
              --out "/out/shard-$JOB_COMPLETION_INDEX"
          resources:
            requests:
              cpu: "2"
          volumeMounts:
            - name: out
              mountPath: /out
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: rayproof-campaign-out
