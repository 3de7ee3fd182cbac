,scenario: .. 
