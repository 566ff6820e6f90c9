# The shards of a `cushion search` as an Indexed Job: pod I (0..N-1) runs
#   cushion search /spec/spec.toml --shard I/N --out /work/shard-I
# with I = JOB_COMPLETION_INDEX and N = SHARDS. N appears three times and
# must agree: completions, parallelism and the SHARDS variable.
# A pod that finds a checkpoint in its folder (a retried index) resumes.
#
# The two-phase run, in this order (each Job reads what the one before wrote):
#   kubectl create configmap cushion-spec --from-file=spec.toml=designs/search-strip.toml
#   kubectl apply -f deploy/k8s/volume.yaml -f deploy/k8s/shards.yaml
#   kubectl wait --for=condition=complete job/cushion-shards --timeout=24h
#   kubectl apply -f deploy/k8s/screen.yaml
#   kubectl wait --for=condition=complete job/cushion-screen --timeout=24h
#   kubectl apply -f deploy/k8s/sweeps.yaml
#   kubectl wait --for=condition=complete job/cushion-sweeps --timeout=24h
#   kubectl apply -f deploy/k8s/merge.yaml
#   kubectl wait --for=condition=complete job/cushion-merge --timeout=24h
# One-phase: skip screen.yaml and sweeps.yaml and set merge.yaml's
# SWEEP_SHARDS to "0".
#
# The image must hold the cushion binary on PATH (deploy/k8s/Dockerfile).
# Untested here (no cluster available): see docs/scale-out.md.
apiVersion: batch/v1
kind: Job
metadata:
  name: cushion-shards
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 8
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: shard
          image: cushion:latest
          env:
            - name: SHARDS
              value: "4"
            - name: THREADS
              value: "1"
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -eu
              id=$JOB_COMPLETION_INDEX
              out=/work/shard-$id
              if [ -f "$out/checkpoint.json" ]; then
                echo "shard $id/$SHARDS: resuming from $out/checkpoint.json"
                exec cushion search --resume "$out" --threads "$THREADS" --quiet
              fi
              echo "shard $id/$SHARDS: $out"
              exec cushion search /spec/spec.toml --shard "$id/$SHARDS" --out "$out" --threads "$THREADS" --quiet
          resources:
            requests:
              cpu: "1"
          volumeMounts:
            - name: work
              mountPath: /work
            - name: spec
              mountPath: /spec
              readOnly: true
      volumes:
        - name: work
          persistentVolumeClaim:
            claimName: cushion-work
        - name: spec
          configMap:
            name: cushion-spec
