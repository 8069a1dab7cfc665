//! Golden text for one small plan, refusals, and the k8s manifest read
//! back with the project's YAML parser. The end-to-end quoting checks
//! (bash running the script) are in tests/emit_slurm.rs.

use super::*;
use vehron_config::yaml::{self, Node, Value};

/// One change that makes a value wrong.
type Spoil<T> = fn(&mut T);

fn plan() -> Plan {
    Plan { name: "pack".into(), vehron: "/opt/vehron/bin/vehron".into(), spec: "/home/ana/study/pack.yaml".into(), results: "/scratch/ana/pack-results".into(), shards: 4, cpus_per_shard: 2 }
}

fn slurm_options() -> SlurmOptions {
    SlurmOptions { time_limit: Some("01:00:00".into()), partition: Some("compute".into()), sbatch_args: vec!["--account=ev-lab".into()] }
}

fn k8s_plan() -> Plan {
    Plan { vehron: "vehron".into(), spec: "study/pack.yaml".into(), results: "study/pack-results".into(), ..plan() }
}

fn k8s_options() -> K8sOptions {
    K8sOptions { image: "registry.example.org/vehron:0.1.0".into(), claim: "vehron-sweep".into(), mount_path: "/data".into(), parallelism: 2, memory: Some("1Gi".into()) }
}

#[test]
fn slurm_script_is_the_golden_text() {
    assert_eq!(slurm_script(&plan(), &slurm_options()).unwrap(), include_str!("golden/pack.slurm.sh"));
}

#[test]
fn k8s_manifest_is_the_golden_text() {
    assert_eq!(k8s_manifest(&k8s_plan(), &k8s_options()).unwrap(), include_str!("golden/pack.k8s.yaml"));
}

fn get<'a>(node: &'a Node, key: &str) -> &'a Node {
    match &node.value {
        Value::Map(entries) => entries.iter().find(|(k, _)| k.name == key).map(|(_, v)| v).unwrap_or_else(|| panic!("no `{key}` at line {}", node.pos.line)),
        _ => panic!("`{key}` asked of {} at line {}", node.type_name(), node.pos.line),
    }
}

fn at<'a>(node: &'a Node, path: &str) -> &'a Node {
    path.split('.').fold(node, |n, part| match part.parse::<usize>() {
        Ok(i) => match &n.value {
            Value::Seq(items) => &items[i],
            _ => panic!("[{i}] asked of {}", n.type_name()),
        },
        Err(_) => get(n, part),
    })
}

fn text(node: &Node) -> &str {
    match &node.value {
        Value::Str { text, .. } => text,
        _ => panic!("expected a string at line {}, found {}", node.pos.line, node.type_name()),
    }
}

fn number(node: &Node) -> f64 {
    match node.value {
        Value::Number(x) => x,
        _ => panic!("expected a number at line {}, found {}", node.pos.line, node.type_name()),
    }
}

fn strings(node: &Node) -> Vec<String> {
    match &node.value {
        Value::Seq(items) => items.iter().map(|n| text(n).to_owned()).collect(),
        _ => panic!("expected a list at line {}", node.pos.line),
    }
}

/// What the kubelet makes of a container argument: `$(NAME)` from the
/// environment when NAME is set, `$$` as `$`, anything else as written.
fn kubelet_expand(arg: &str, env: &[(&str, &str)]) -> String {
    let mut out = String::new();
    let mut rest = arg;
    while let Some(at) = rest.find('$') {
        out.push_str(&rest[..at]);
        rest = &rest[at..];
        if let Some(after) = rest.strip_prefix("$$") {
            out.push('$');
            rest = after;
        } else if let Some((name, after)) = rest.strip_prefix("$(").and_then(|r| r.split_once(')')) {
            match env.iter().find(|(k, _)| *k == name) {
                Some((_, v)) => out.push_str(v),
                None => out.push_str(&rest[..name.len() + 3]),
            }
            rest = after;
        } else {
            out.push('$');
            rest = &rest[1..];
        }
    }
    out + rest
}

#[test]
fn k8s_manifest_parses_back_into_an_indexed_job_and_a_suspended_merge() {
    let doc = yaml::parse(&k8s_manifest(&k8s_plan(), &k8s_options()).unwrap(), yaml::Limits::default()).unwrap();
    assert_eq!((text(at(&doc, "apiVersion")), text(at(&doc, "kind"))), ("v1", "List"));
    let shards = at(&doc, "items.0");
    assert_eq!((text(at(shards, "apiVersion")), text(at(shards, "kind")), text(at(shards, "metadata.name"))), ("batch/v1", "Job", "pack-shards"));
    assert_eq!(text(at(shards, "spec.completionMode")), "Indexed");
    assert_eq!((number(at(shards, "spec.completions")), number(at(shards, "spec.parallelism"))), (4.0, 2.0));
    let pod = at(shards, "spec.template.spec");
    assert_eq!(text(at(pod, "restartPolicy")), "Never");
    let c = at(pod, "containers.0");
    assert_eq!(text(at(c, "image")), "registry.example.org/vehron:0.1.0");
    assert_eq!(strings(at(c, "command")), ["vehron"]);
    assert_eq!((text(at(c, "resources.requests.cpu")), text(at(c, "resources.limits.memory"))), ("2", "1Gi"));
    assert_eq!((text(at(c, "volumeMounts.0.name")), text(at(c, "volumeMounts.0.mountPath"))), ("sweep", "/data"));
    assert_eq!((text(at(pod, "volumes.0.name")), text(at(pod, "volumes.0.persistentVolumeClaim.claimName"))), ("sweep", "vehron-sweep"));
    let args: Vec<String> = strings(at(c, "args")).iter().map(|a| kubelet_expand(a, &[("JOB_COMPLETION_INDEX", "3")])).collect();
    assert_eq!(args, ["sweep", "/data/study/pack.yaml", "--shard", "3/4", "--jobs", "2", "--output", "/data/study/pack-results/shard-3"]);

    let merge = at(&doc, "items.1");
    assert_eq!(text(at(merge, "metadata.name")), "pack-merge");
    assert_eq!(at(merge, "spec.suspend").value, Value::Bool(true));
    assert!(matches!(&at(merge, "spec").value, Value::Map(e) if !e.iter().any(|(k, _)| k.name == "completionMode")));
    let m = at(merge, "spec.template.spec.containers.0");
    let dirs: Vec<String> = (0..4).map(|i| format!("/data/study/pack-results/shard-{i}")).collect();
    let expected: Vec<String> = ["sweep", "merge"].iter().map(|s| s.to_string()).chain(dirs).chain(["--output".into(), "/data/study/pack-results/merged".into()]).collect();
    assert_eq!(strings(at(m, "args")), expected);
    assert_eq!(text(at(merge, "spec.template.spec.volumes.0.persistentVolumeClaim.claimName")), "vehron-sweep");
    match &at(&doc, "items").value {
        Value::Seq(items) => assert_eq!(items.len(), 2),
        _ => panic!("items is not a list"),
    }
}

#[test]
fn hostile_paths_reach_the_pods_unchanged() {
    let hostile = "st udy/it's \"$(HOME)\" $x #c: d\\e\n%a";
    let p = Plan { spec: format!("{hostile}/pack.yaml"), results: format!("{hostile}/out"), vehron: "/opt/v $(X)/vehron".into(), ..k8s_plan() };
    let doc = yaml::parse(&k8s_manifest(&p, &k8s_options()).unwrap(), yaml::Limits::default()).unwrap();
    let env = [("JOB_COMPLETION_INDEX", "1"), ("HOME", "/root"), ("X", "x")];
    let c = at(&doc, "items.0.spec.template.spec.containers.0");
    assert_eq!(kubelet_expand(&strings(at(c, "command"))[0], &env), "/opt/v $(X)/vehron");
    let args: Vec<String> = strings(at(c, "args")).iter().map(|a| kubelet_expand(a, &env)).collect();
    assert_eq!(args[1], format!("/data/{hostile}/pack.yaml"));
    assert_eq!(args[3], "1/4");
    assert_eq!(args[7], format!("/data/{hostile}/out/shard-1"));
    let m = at(&doc, "items.1.spec.template.spec.containers.0");
    let margs: Vec<String> = strings(at(m, "args")).iter().map(|a| kubelet_expand(a, &env)).collect();
    assert_eq!(margs.last().unwrap(), &format!("/data/{hostile}/out/merged"));
}

#[test]
fn k8s_paths_must_lie_inside_the_volume() {
    for (spec, results) in [("/home/ana/pack.yaml", "out"), ("pack.yaml", "../out"), ("a/../../pack.yaml", "out")] {
        let p = Plan { spec: spec.into(), results: results.into(), ..k8s_plan() };
        let e = k8s_manifest(&p, &k8s_options()).unwrap_err();
        assert!(e.message.contains("is not a path inside the volume"), "{e}");
        assert!(e.hint.contains("mounted at /data"), "{e}");
    }
}

#[test]
fn bad_k8s_options_are_refused_by_name() {
    let cases: [(Spoil<K8sOptions>, &str); 6] = [
        (|o| o.image = "my image".into(), "is not a container image"),
        (|o| o.claim = "Vehron_Sweep".into(), "is not a PersistentVolumeClaim name"),
        (|o| o.mount_path = "data".into(), "is not a mount path"),
        (|o| o.mount_path = "/".into(), "is not a mount path"),
        (|o| o.parallelism = 5, "--parallelism 5 is out of range: expected 1 to the shard count, 4"),
        (|o| o.memory = Some("1 GB".into()), "is not a memory quantity"),
    ];
    for (spoil, expected) in cases {
        let mut o = k8s_options();
        spoil(&mut o);
        let e = k8s_manifest(&k8s_plan(), &o).unwrap_err();
        assert!(e.message.contains(expected), "{e}");
    }
}

#[test]
fn bad_plans_and_slurm_options_are_refused_by_name() {
    let plans: [(Spoil<Plan>, &str); 5] = [
        (|p| p.shards = 0, "--shards 0 is out of range: expected 1 to 10000"),
        (|p| p.shards = MAX_SHARDS + 1, "--shards 10001 is out of range"),
        (|p| p.cpus_per_shard = 0, "--cpus-per-task 0 is out of range"),
        (|p| p.name = "Pack".into(), "`Pack` is not a job name"),
        (|p| p.spec = String::new(), "the sweep file is an empty path"),
    ];
    for (spoil, expected) in plans {
        let mut p = plan();
        spoil(&mut p);
        let e = slurm_script(&p, &SlurmOptions::default()).unwrap_err();
        assert!(e.message.contains(expected), "{e}");
    }
    let options: [(Spoil<SlurmOptions>, &str); 3] = [
        (|o| o.time_limit = Some("1h".into()), "`1h` is not a Slurm time limit"),
        (|o| o.partition = Some("a b".into()), "`a b` is not a partition name"),
        (|o| o.sbatch_args = vec!["account=x".into()], "`account=x` is not an sbatch option"),
    ];
    for (spoil, expected) in options {
        let mut o = slurm_options();
        spoil(&mut o);
        let e = slurm_script(&plan(), &o).unwrap_err();
        assert!(e.message.contains(expected), "{e}");
    }
}

#[test]
fn names_come_from_file_names_as_dns_labels() {
    assert_eq!(name_from("Pack & Climate"), "pack-climate");
    assert_eq!(name_from("--__--"), "sweep");
    assert_eq!(name_from("pack_v2.sweep"), "pack-v2-sweep");
    let long = name_from(&"ab-".repeat(40));
    assert!(long.len() <= MAX_NAME_CHARS && !long.ends_with('-'), "{long}");
    assert_eq!(check_name(&long), Ok(()));
    assert_eq!(check_name("pack-2"), Ok(()));
    for bad in ["", "-pack", "pack-", "pa ck", "Pack", &"a".repeat(41)] {
        assert!(check_name(bad).is_err(), "{bad}");
    }
    assert_eq!(check_name("Pack & Climate").unwrap_err().hint, "for example --name pack-climate");
}

#[test]
fn one_shard_reads_in_the_singular_and_still_merges() {
    let p = Plan { shards: 1, ..plan() };
    let s = slurm_script(&p, &SlurmOptions::default()).unwrap();
    assert!(s.contains("1 shard as one job array") && s.contains("--array=0-0 ") && s.contains("for ((i = 0; i < 1; i++))"), "{s}");
    assert!(!s.contains("--time") && !s.contains("--partition"), "{s}");
}
