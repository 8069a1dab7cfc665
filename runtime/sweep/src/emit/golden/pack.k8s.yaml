# Sweep `pack` on Kubernetes: 4 shards as one Indexed Job, then one merge Job.
# Written by `vehron sweep emit k8s`. The sweep file and the files it names must be
# on the volume (claim "vehron-sweep", mounted at /data) first. Then:
#     kubectl apply -f THIS_FILE
#     kubectl wait --for=condition=complete --timeout=24h job/pack-shards
#     kubectl patch job/pack-merge --type=merge -p '{"spec":{"suspend":false}}'
#     kubectl wait --for=condition=complete --timeout=1h job/pack-merge
# The merge Job is created suspended: Kubernetes has no dependency between Jobs,
# so it runs when resumed, after every shard succeeded. A shard's pod that is
# retried resumes from its journal on the volume.
apiVersion: v1
kind: List
items:
  - apiVersion: batch/v1
    kind: Job
    metadata:
      name: "pack-shards"
      labels:
        app.kubernetes.io/name: vehron-sweep
        app.kubernetes.io/instance: "pack"
        app.kubernetes.io/component: shard
    spec:
      completionMode: Indexed
      completions: 4
      parallelism: 2
      backoffLimitPerIndex: 2
      template:
        metadata:
          labels:
            app.kubernetes.io/name: vehron-sweep
            app.kubernetes.io/instance: "pack"
            app.kubernetes.io/component: shard
        spec:
          restartPolicy: Never
          containers:
            - name: shard
              image: "registry.example.org/vehron:0.1.0"
              command:
                - "vehron"
              args:
                - "sweep"
                - "/data/study/pack.yaml"
                - "--shard"
                - "$(JOB_COMPLETION_INDEX)/4"
                - "--jobs"
                - "2"
                - "--output"
                - "/data/study/pack-results/shard-$(JOB_COMPLETION_INDEX)"
              resources:
                requests:
                  cpu: "2"
                  memory: "1Gi"
                limits:
                  cpu: "2"
                  memory: "1Gi"
              volumeMounts:
                - name: sweep
                  mountPath: "/data"
          volumes:
            - name: sweep
              persistentVolumeClaim:
                claimName: "vehron-sweep"
  - apiVersion: batch/v1
    kind: Job
    metadata:
      name: "pack-merge"
      labels:
        app.kubernetes.io/name: vehron-sweep
        app.kubernetes.io/instance: "pack"
        app.kubernetes.io/component: merge
    spec:
      completions: 1
      parallelism: 1
      backoffLimit: 2
      suspend: true
      template:
        metadata:
          labels:
            app.kubernetes.io/name: vehron-sweep
            app.kubernetes.io/instance: "pack"
            app.kubernetes.io/component: merge
        spec:
          restartPolicy: Never
          containers:
            - name: merge
              image: "registry.example.org/vehron:0.1.0"
              command:
                - "vehron"
              args:
                - "sweep"
                - "merge"
                - "/data/study/pack-results/shard-0"
                - "/data/study/pack-results/shard-1"
                - "/data/study/pack-results/shard-2"
                - "/data/study/pack-results/shard-3"
                - "--output"
                - "/data/study/pack-results/merged"
              resources:
                requests:
                  cpu: "1"
                  memory: "1Gi"
                limits:
                  cpu: "1"
                  memory: "1Gi"
              volumeMounts:
                - name: sweep
                  mountPath: "/data"
          volumes:
            - name: sweep
              persistentVolumeClaim:
                claimName: "vehron-sweep"
