scenario: ../scenarios/paper-p2p-0.5kg.yaml
mode: monte_carlo
flights: 2
overrides: {[a]: 5}
