# The merge of scripts/campaign-job.yaml's shards: apply it once that Job is
# complete (`kubectl wait --for=condition=complete job/rayproof-campaign`).
# `campaign merge` refuses a missing, doubled or foreign shard, so a merge
# run too early fails rather than reporting part of the campaign.
apiVersion: batch/v1
kind: Job
metadata:
  name: rayproof-campaign-merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: rayproof:latest
          command: ["sh", "-c"]
          args:
            - exec rayproof campaign merge /out/shard-*/report.json --out /out/merged
          volumeMounts:
            - name: out
              mountPath: /out
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: rayproof-campaign-out
