fn main() {
    println!("spat");
}
