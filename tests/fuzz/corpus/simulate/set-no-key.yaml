#set =1
