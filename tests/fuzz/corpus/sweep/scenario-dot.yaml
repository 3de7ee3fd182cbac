scenario: .
mode: grid
