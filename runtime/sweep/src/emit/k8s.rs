//! The Kubernetes form: one manifest (a `v1` `List`, so it is one YAML
//! document for `kubectl apply -f`) holding an Indexed Job — completion
//! index = shard — and the merge Job.
//!
//! Kubernetes has no dependency between Jobs, so the merge Job is created
//! suspended (`suspend: true`) and the manifest's header gives the two
//! commands that resume it once the shards' Job is complete. Both Jobs
//! mount one PersistentVolumeClaim (ReadWriteMany when pods land on
//! several nodes) that holds the sweep file, its inputs and the results;
//! the plan's paths are relative to that volume's root.
//!
//! Containers run `vehron` without a shell (only the program is needed
//! in the image); the kubelet puts the index into the arguments through
//! `$(JOB_COMPLETION_INDEX)`, the variable the Job controller sets in
//! every pod of an Indexed Job.

use super::quote::{kubelet_literal, yaml_string};
use super::{EmitError, Plan};
use std::fmt::Write;

/// What Kubernetes needs beyond the [`Plan`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct K8sOptions {
    /// Container image with `vehron` in it.
    pub image: String,
    /// PersistentVolumeClaim holding the sweep file, its inputs and the results.
    pub claim: String,
    /// Where the claim is mounted in the containers (absolute).
    pub mount_path: String,
    /// Pods running at once (at most the shard count).
    pub parallelism: u32,
    /// Memory each pod requests and is limited to (`2Gi`); none: the namespace's default.
    pub memory: Option<String>,
}

/// Retries of one shard before its index counts as failed: a pod evicted
/// or killed resumes its shard from the journal on the volume.
const RETRIES_PER_SHARD: u32 = 2;

/// The manifest for `plan`; `plan.spec` and `plan.results` are paths
/// inside the volume, relative to its root.
pub fn k8s_manifest(plan: &Plan, o: &K8sOptions) -> Result<String, EmitError> {
    plan.check()?;
    check_options(plan, o)?;
    let mount = o.mount_path.trim_end_matches('/');
    let in_volume = |what: &str, p: &str| -> Result<String, EmitError> {
        if p.starts_with('/') || p.split('/').any(|part| part == "..") {
            return Err(EmitError::new(format!("{what} `{p}` is not a path inside the volume"), format!("give it relative to the volume's root, without `..` (the volume is mounted at {mount})")));
        }
        Ok(format!("{mount}/{}", p.trim_start_matches("./")))
    };
    let spec = in_volume("the sweep file", &plan.spec)?;
    let results = in_volume("the results folder", &plan.results)?;
    let inside = Plan { spec, results, ..plan.clone() };
    let (name, n) = (&plan.name, plan.shards);
    let index = "$(JOB_COMPLETION_INDEX)";

    let mut shard_args = vec![lit("sweep"), lit(&inside.spec), lit("--shard"), format!("{index}/{n}"), lit("--jobs"), plan.cpus_per_shard.to_string(), lit("--output")];
    shard_args.push(format!("{}/shard-{index}", kubelet_literal(inside.results.trim_end_matches('/'))));
    let mut merge_args = vec![lit("sweep"), lit("merge")];
    merge_args.extend((0..n).map(|i| lit(&inside.shard_dir(i))));
    merge_args.extend([lit("--output"), lit(&inside.merged_dir())]);

    let mut s = String::new();
    let w = &mut s;
    writeln!(w, "# Sweep `{name}` on Kubernetes: {n} shard{} as one Indexed Job, then one merge Job.", if n == 1 { "" } else { "s" }).unwrap();
    writeln!(w, "# Written by `vehron sweep emit k8s`. The sweep file and the files it names must be").unwrap();
    writeln!(w, "# on the volume (claim {}, mounted at {mount}) first. Then:", yaml_string(&o.claim)).unwrap();
    writeln!(w, "#     kubectl apply -f THIS_FILE").unwrap();
    writeln!(w, "#     kubectl wait --for=condition=complete --timeout=24h job/{name}-shards").unwrap();
    writeln!(w, "#     kubectl patch job/{name}-merge --type=merge -p '{{\"spec\":{{\"suspend\":false}}}}'").unwrap();
    writeln!(w, "#     kubectl wait --for=condition=complete --timeout=1h job/{name}-merge").unwrap();
    writeln!(w, "# The merge Job is created suspended: Kubernetes has no dependency between Jobs,").unwrap();
    writeln!(w, "# so it runs when resumed, after every shard succeeded. A shard's pod that is").unwrap();
    writeln!(w, "# retried resumes from its journal on the volume.").unwrap();
    writeln!(w, "apiVersion: v1").unwrap();
    writeln!(w, "kind: List").unwrap();
    writeln!(w, "items:").unwrap();
    let shards = Job { name: format!("{name}-shards"), role: "shard", indexed_completions: Some(n), parallelism: o.parallelism, suspend: false, args: shard_args };
    shards.write(w, plan, o);
    let merge = Job { name: format!("{name}-merge"), role: "merge", indexed_completions: None, parallelism: 1, suspend: true, args: merge_args };
    merge.write(w, plan, o);
    Ok(s)
}

/// A literal container argument.
fn lit(text: &str) -> String {
    kubelet_literal(text)
}

struct Job {
    name: String,
    role: &'static str,
    indexed_completions: Option<u32>,
    parallelism: u32,
    suspend: bool,
    args: Vec<String>,
}

impl Job {
    fn write(&self, w: &mut String, plan: &Plan, o: &K8sOptions) {
        let q = yaml_string;
        let labels = |w: &mut String, indent: &str| {
            writeln!(w, "{indent}labels:").unwrap();
            writeln!(w, "{indent}  app.kubernetes.io/name: vehron-sweep").unwrap();
            writeln!(w, "{indent}  app.kubernetes.io/instance: {}", q(&plan.name)).unwrap();
            writeln!(w, "{indent}  app.kubernetes.io/component: {}", self.role).unwrap();
        };
        writeln!(w, "  - apiVersion: batch/v1").unwrap();
        writeln!(w, "    kind: Job").unwrap();
        writeln!(w, "    metadata:").unwrap();
        writeln!(w, "      name: {}", q(&self.name)).unwrap();
        labels(w, "      ");
        writeln!(w, "    spec:").unwrap();
        match self.indexed_completions {
            Some(n) => {
                writeln!(w, "      completionMode: Indexed").unwrap();
                writeln!(w, "      completions: {n}").unwrap();
                writeln!(w, "      parallelism: {}", self.parallelism).unwrap();
                writeln!(w, "      backoffLimitPerIndex: {RETRIES_PER_SHARD}").unwrap();
            }
            None => {
                writeln!(w, "      completions: 1").unwrap();
                writeln!(w, "      parallelism: 1").unwrap();
                writeln!(w, "      backoffLimit: {RETRIES_PER_SHARD}").unwrap();
            }
        }
        if self.suspend {
            writeln!(w, "      suspend: true").unwrap();
        }
        writeln!(w, "      template:").unwrap();
        writeln!(w, "        metadata:").unwrap();
        labels(w, "          ");
        writeln!(w, "        spec:").unwrap();
        writeln!(w, "          restartPolicy: Never").unwrap();
        writeln!(w, "          containers:").unwrap();
        writeln!(w, "            - name: {}", self.role).unwrap();
        writeln!(w, "              image: {}", q(&o.image)).unwrap();
        writeln!(w, "              command:").unwrap();
        writeln!(w, "                - {}", q(&lit(&plan.vehron))).unwrap();
        writeln!(w, "              args:").unwrap();
        for a in &self.args {
            writeln!(w, "                - {}", q(a)).unwrap();
        }
        let cpus = if self.indexed_completions.is_some() { plan.cpus_per_shard } else { 1 };
        writeln!(w, "              resources:").unwrap();
        for kind in ["requests", "limits"] {
            writeln!(w, "                {kind}:").unwrap();
            writeln!(w, "                  cpu: {}", q(&cpus.to_string())).unwrap();
            if let Some(m) = &o.memory {
                writeln!(w, "                  memory: {}", q(m)).unwrap();
            }
        }
        writeln!(w, "              volumeMounts:").unwrap();
        writeln!(w, "                - name: sweep").unwrap();
        writeln!(w, "                  mountPath: {}", q(o.mount_path.trim_end_matches('/'))).unwrap();
        writeln!(w, "          volumes:").unwrap();
        writeln!(w, "            - name: sweep").unwrap();
        writeln!(w, "              persistentVolumeClaim:").unwrap();
        writeln!(w, "                claimName: {}", q(&o.claim)).unwrap();
    }
}

fn check_options(plan: &Plan, o: &K8sOptions) -> Result<(), EmitError> {
    if o.image.is_empty() || o.image.chars().any(|c| c.is_whitespace() || c.is_control()) {
        return Err(EmitError::new(format!("`{}` is not a container image", o.image), "for example --image registry.example.org/vehron:0.1.0"));
    }
    let dns_name = |s: &str| {
        !s.is_empty() && s.len() <= 253 && s.bytes().all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'-' || b == b'.') && !s.starts_with(['-', '.']) && !s.ends_with(['-', '.'])
    };
    if !dns_name(&o.claim) {
        return Err(EmitError::new(format!("`{}` is not a PersistentVolumeClaim name", o.claim), "lower-case letters, digits, `-` and `.`; `kubectl get pvc` lists them"));
    }
    let mount = o.mount_path.trim_end_matches('/');
    if !o.mount_path.starts_with('/') || mount.is_empty() || mount.chars().any(char::is_control) {
        return Err(EmitError::new(format!("`{}` is not a mount path", o.mount_path), "an absolute folder in the container other than /, for example /data"));
    }
    if o.parallelism == 0 || o.parallelism > plan.shards {
        return Err(EmitError::new(
            format!("--parallelism {} is out of range: expected 1 to the shard count, {}", o.parallelism, plan.shards),
            "pods beyond the shard count would have nothing to run",
        ));
    }
    if let Some(m) = &o.memory {
        let digits = m.trim_end_matches(|c: char| c.is_ascii_alphabetic());
        let suffix = &m[digits.len()..];
        let known = ["", "k", "M", "G", "T", "Ki", "Mi", "Gi", "Ti"].contains(&suffix);
        if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) || !known {
            return Err(EmitError::new(format!("`{m}` is not a memory quantity"), "a whole number with a suffix such as Mi or Gi, for example 2Gi"));
        }
    }
    Ok(())
}
