name: "café"
