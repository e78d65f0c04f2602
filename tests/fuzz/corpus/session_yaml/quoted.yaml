object: "a: b"
