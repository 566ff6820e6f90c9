# The nonlinear sweeps of a two-phase sharded search as an Indexed Job:
# pod I (0..M-1) runs
#   cushion sweep /work/screen --shard I/M --out /work/sweep-I
# on the screened search of deploy/k8s/screen.yaml, with I =
# JOB_COMPLETION_INDEX and M = SWEEP_SHARDS: the sweep units u with
# u mod M = I (unit 0 is the stiff seat, unit j+1 the target j). There are
# at most top_k + 1 units (screen.json's sweep_units), so pods beyond that
# are idle. M appears three times and must agree: completions, parallelism
# and the SWEEP_SHARDS variable (and merge.yaml's SWEEP_SHARDS).
# A pod that finds a checkpoint in its folder (a retried index) resumes.
#
#   kubectl wait --for=condition=complete job/cushion-screen --timeout=24h
#   kubectl apply -f deploy/k8s/sweeps.yaml
#   kubectl wait --for=condition=complete job/cushion-sweeps --timeout=24h
#   kubectl apply -f deploy/k8s/merge.yaml
#
# Untested here (no cluster available): see docs/scale-out.md.
apiVersion: batch/v1
kind: Job
metadata:
  name: cushion-sweeps
spec:
  completionMode: Indexed
  completions: 3
  parallelism: 3
  backoffLimit: 6
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: sweep
          image: cushion:latest
          env:
            - name: SWEEP_SHARDS
              value: "3"
            - name: THREADS
              value: "1"
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -eu
              id=$JOB_COMPLETION_INDEX
              out=/work/sweep-$id
              if [ -f "$out/checkpoint.json" ]; then
                echo "sweep shard $id/$SWEEP_SHARDS: resuming from $out/checkpoint.json"
                exec cushion search --resume "$out" --threads "$THREADS" --quiet
              fi
              echo "sweep shard $id/$SWEEP_SHARDS: /work/screen -> $out"
              exec cushion sweep /work/screen --shard "$id/$SWEEP_SHARDS" --out "$out" --threads "$THREADS" --quiet
          resources:
            requests:
              cpu: "1"
          volumeMounts:
            - name: work
              mountPath: /work
      volumes:
        - name: work
          persistentVolumeClaim:
            claimName: cushion-work
