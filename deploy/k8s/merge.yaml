# The final merge of a sharded search. Two-phase (SWEEP_SHARDS = M > 0):
#   cushion merge /work/sweep-0 … /work/sweep-(M-1) --out /work/result
# once job/cushion-sweeps (deploy/k8s/sweeps.yaml) is complete; M must equal
# the sweep Job's completions. One-phase (SWEEP_SHARDS = "0", skipping
# screen.yaml and sweeps.yaml):
#   cushion merge /work/shard-0 … /work/shard-(N-1) --out /work/result
# once job/cushion-shards is complete; SHARDS = N must equal the shard
# Job's completions. Either way /work/result then holds the same files as a
# one-machine `cushion search SPEC --out DIR`.
#
#   kubectl wait --for=condition=complete job/cushion-sweeps --timeout=24h
#   kubectl apply -f deploy/k8s/merge.yaml
#   kubectl wait --for=condition=complete job/cushion-merge --timeout=24h
#
# Untested here (no cluster available): see docs/scale-out.md.
apiVersion: batch/v1
kind: Job
metadata:
  name: cushion-merge
spec:
  completions: 1
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: cushion:latest
          env:
            - name: SHARDS
              value: "4"
            - name: SWEEP_SHARDS
              value: "3"
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -eu
              if [ "$SWEEP_SHARDS" -gt 0 ]; then
                prefix=/work/sweep- count=$SWEEP_SHARDS
              else
                prefix=/work/shard- count=$SHARDS
              fi
              set --
              i=0
              while [ "$i" -lt "$count" ]; do
                set -- "$@" "$prefix$i"
                i=$((i + 1))
              done
              exec cushion merge "$@" --out /work/result --quiet
          volumeMounts:
            - name: work
              mountPath: /work
      volumes:
        - name: work
          persistentVolumeClaim:
            claimName: cushion-work
