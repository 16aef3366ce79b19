# A campaign as a Kubernetes Indexed Job: one pod per shard, the shard index
# from JOB_COMPLETION_INDEX (0-based, as `--shard k/N` expects), results on a
# shared volume, then a merge.
#
#   kubectl apply -f scripts/k8s-campaign.yaml
#   kubectl wait --for=condition=complete job/imcpitch-campaign --timeout=2h
#   kubectl apply -f - <<< "$(sed -n '/^# MERGE-JOB/,$p' scripts/k8s-campaign.yaml | sed 's/^# //')"
#
# The image holds the release binary at /usr/local/bin/imcpitch and the specs
# under /opt/imcpitch/campaigns (e.g. FROM a Rust image: `cargo build
# --release` and copy). A pod that is rescheduled restarts with --resume.
# Shards run with --no-fail (a shard violating a requirement is still a
# completed pod); the merge judges all runs and exits 1 if a requirement fails.
apiVersion: batch/v1
kind: Job
metadata:
  name: imcpitch-campaign
spec:
  completionMode: Indexed
  completions: 8          # N: the number of shards
  parallelism: 8
  backoffLimit: 16
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: shard
          image: imcpitch:latest
          env:
            - name: SHARDS
              value: "8"  # keep equal to completions
          command: ["/bin/sh", "-c"]
          args:
            - >-
              exec imcpitch campaign /opt/imcpitch/campaigns/speed-delay.toml
              --shard "${JOB_COMPLETION_INDEX}/${SHARDS}"
              --out "/results/campaign-speed-delay/shard-${JOB_COMPLETION_INDEX}-of-${SHARDS}"
              --threads 4 --resume --no-fail --progress-interval 60
          resources:
            requests: { cpu: "4", memory: 2Gi }
          volumeMounts:
            - { name: results, mountPath: /results }
      volumes:
        - name: results
          persistentVolumeClaim: { claimName: imcpitch-results }
# MERGE-JOB (run after the Indexed Job completed):
# apiVersion: batch/v1
# kind: Job
# metadata:
#   name: imcpitch-campaign-merge
# spec:
#   template:
#     spec:
#       restartPolicy: OnFailure
#       containers:
#         - name: merge
#           image: imcpitch:latest
#           command: ["/bin/sh", "-c"]
#           args:
#             - >-
#               exec imcpitch merge /results/campaign-speed-delay/shard-*-of-8
#               --out /results/campaign-speed-delay
#           volumeMounts:
#             - { name: results, mountPath: /results }
#       volumes:
#         - name: results
#           persistentVolumeClaim: { claimName: imcpitch-results }
