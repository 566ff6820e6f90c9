# Shared work folder of a sharded `cushion search` on Kubernetes: every
# family shard writes /work/shard-I, the screen merge /work/screen, every
# sweep shard /work/sweep-I, and the final merge /work/result.
# ReadWriteMany needs a storage class that supports it (NFS, CephFS, EFS,
# Azure Files, ...); set storageClassName for your cluster.
# Untested here: see docs/scale-out.md.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: cushion-work
spec:
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 1Gi
  # storageClassName: nfs-client
