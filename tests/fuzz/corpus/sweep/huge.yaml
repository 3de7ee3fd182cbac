scenario: ../scenarios/paper-p2p-0.5kg.yaml
mode: monte_carlo
flights: 100000000
