start: .
