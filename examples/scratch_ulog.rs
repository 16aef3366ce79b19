fn main() {
    let p = std::path::PathBuf::from(std::env::args().nth(1).unwrap());
    let paths: Vec<String> = std::env::args().skip(2).collect();
    let s = imcpitch::identify::log::read_ulog_series(&p, &paths).unwrap();
    println!("topics: {}", s.topics.join(" "));
    for (k, v) in &s.fields { println!("{k}: {}", v.join(" ")); }
    for (i, v) in s.series.iter().enumerate() {
        println!("{}: {} samples, t {:?}..{:?}", paths[i], v.len(), v.first(), v.last());
    }
}
