#set payload=[1,2]
