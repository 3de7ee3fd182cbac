start: ""
