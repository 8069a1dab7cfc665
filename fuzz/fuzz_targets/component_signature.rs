//! Arbitrary bytes as a signed (or unsigned) component: reading the
//! signature, stripping it and signing must never panic, and whatever
//! signs must verify as signed by that key.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = vehron_signing::verify(data);
    let _ = vehron_signing::strip(data);
    let key = vehron_signing::SigningKey::from_bytes(&[7; 32]);
    if let Ok(signed) = vehron_signing::sign(data, &key) {
        let signer = vehron_signing::verify(&signed).expect("a file just signed verifies").expect("and is signed");
        assert_eq!(signer.public_key, vehron_signing::public_key(&key));
    }
});
