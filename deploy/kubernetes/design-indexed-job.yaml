# A `gearphase design` search as a Kubernetes Indexed Job, one part per completion index, and the
# merge as a second Job. UNTESTED here (no cluster was available; docs/design-explorer.md says
# what was and was not run). Before applying:
#   - build an image with the gearphase binary on its PATH and put its name in both `image:`;
#   - create a ReadWriteMany PersistentVolumeClaim named gearphase-design (every pod writes its
#     part into the same directory);
#   - set PARTS and `completions`/`parallelism` to the same N, and the search's options in args.
# Then the parts, a wait for all of them, and the merge:
#   kubectl apply -f design-indexed-job.yaml -l step=parts
#   kubectl wait --for=condition=complete job/gearphase-design --timeout=24h
#   kubectl apply -f design-indexed-job.yaml -l step=merge
apiVersion: batch/v1
kind: Job
metadata:
  name: gearphase-design
  labels:
    app: gearphase
    step: parts
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  # retries per part (Kubernetes 1.29 or newer; on older clusters use backoffLimit)
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: part
          image: gearphase:latest
          env:
            - name: PARTS
              value: "16"
            - name: RAYON_NUM_THREADS
              value: "2"
          command: ["/bin/sh", "-c"]
          # JOB_COMPLETION_INDEX counts from 0, parts from 1; a pod that is retried continues
          # from its journal
          args:
            - |
              set -eu
              k=$((JOB_COMPLETION_INDEX + 1))
              resume=""
              [ -e "/results/part-$k-of-$PARTS.partial" ] && resume="--resume"
              exec gearphase design --ratio 4 --teeth-min 14 --teeth-max 60 \
                --omega 0.3:1.5:25 --shard "$k/$PARTS" --out /results --yes $resume
          resources:
            requests:
              cpu: "2"
            limits:
              cpu: "2"
          volumeMounts:
            - name: results
              mountPath: /results
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: gearphase-design
---
apiVersion: batch/v1
kind: Job
metadata:
  name: gearphase-design-merge
  labels:
    app: gearphase
    step: merge
spec:
  backoffLimit: 0
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: gearphase:latest
          command: ["gearphase", "design", "merge", "/results"]
          volumeMounts:
            - name: results
              mountPath: /results
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: gearphase-design
