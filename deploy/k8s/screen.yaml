# Merge 1 of a two-phase sharded search: puts the family shards written by
# deploy/k8s/shards.yaml together and stops before the nonlinear sweeps
#   cushion merge /work/shard-0 … --screen --out /work/screen
# leaving the screened search (checkpoint.json, screen.json) for the sweep
# shards (deploy/k8s/sweeps.yaml). Apply it once job/cushion-shards is
# complete (kubectl wait --for=condition=complete). SHARDS must equal the
# shard Job's completions.
#
#   kubectl wait --for=condition=complete job/cushion-shards --timeout=24h
#   kubectl apply -f deploy/k8s/screen.yaml
#   kubectl wait --for=condition=complete job/cushion-screen --timeout=24h
#   kubectl apply -f deploy/k8s/sweeps.yaml
#
# Untested here (no cluster available): see docs/scale-out.md.
apiVersion: batch/v1
kind: Job
metadata:
  name: cushion-screen
spec:
  completions: 1
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: screen
          image: cushion:latest
          env:
            - name: SHARDS
              value: "4"
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -eu
              set --
              i=0
              while [ "$i" -lt "$SHARDS" ]; do
                set -- "$@" "/work/shard-$i"
                i=$((i + 1))
              done
              exec cushion merge "$@" --screen --out /work/screen --quiet
          volumeMounts:
            - name: work
              mountPath: /work
      volumes:
        - name: work
          persistentVolumeClaim:
            claimName: cushion-work
